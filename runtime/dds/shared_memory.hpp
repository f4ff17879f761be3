// Cyclone's shared-memory transport (iceoryx), for exgrasp's processes on one host.
// EXG_SHM=1 turns it on when iox-roudi runs (bringup/roudi.toml sizes its memory for
// exgrasp's clouds) and says why it stays off when it does not: every topic whose
// QoS shared memory can carry (keep-last, volatile or transient-local; the sensor and
// state profiles) then goes through it between processes, clouds included, and the
// rest over loopback as before.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>

#include <dds/dds.h>

struct ddsi_serdata;

namespace exg::dds {

// Whether an iox-roudi answers on this host: its socket (iceoryx 2 on Linux names it
// /tmp/roudi) takes a datagram.
bool roudi_running(const std::string& socket = "/tmp/roudi");

// The configuration fragment EXG_SHM asks for, to append to CYCLONEDDS_URI; empty
// when shared memory is off, with `why_not` saying why when it was asked for.
// @throws std::runtime_error for an EXG_SHM that is not 0/1/off/on.
std::string shared_memory_fragment(std::string& why_not);

// Decides for this process, on the first call (its first participant's), whether
// shared memory is on: appends the fragment to CYCLONEDDS_URI, or warns why it stays
// off when EXG_SHM asked for it. Later calls do nothing.
void apply_shared_memory();
// What that decided: on, or off and why (empty when EXG_SHM did not ask for it).
bool shared_memory_on();
const std::string& shared_memory_why_off();

// Keeps a writer of a keyed type that is not fixed-size (Heartbeat, LifecycleState:
// a string key) off shared memory, when it is on: Cyclone 0.10.2 reads the key of
// such a sample from the chunk it serialised it into as if it were idlc's C struct,
// and crashes. A finite deadline is what its writers' shared-memory check refuses;
// ten years of it (the wire holds up to 68) changes nothing else (readers ask for none).
void keep_keyed_writer_off_shared_memory(dds_qos_t* qos, const dds_topic_descriptor_t* type);

// dds_writecdr of a sample made from bytes (a replayed recording) reaches readers in
// other processes that take the topic over shared memory only if the sample carries
// a chunk: this lends one from `writer` and copies the payload of `cdr` (`size` bytes,
// encapsulation header included) into it, when the writer has shared memory. False
// when it has and iceoryx could lend no chunk.
bool attach_shared_memory_copy(dds_entity_t writer, ddsi_serdata* sample, const uint8_t* cdr, size_t size);

}  // namespace exg::dds
