// Taking samples as CDR, for Reader<T>: each received sample is deserialised once,
// from Cyclone's own received copy straight into the C++ message (the generated
// Traits<T>::cdr_read), never through idlc's C struct.
#pragma once
#include <functional>
#include <string>

#include <dds/dds.h>

#include "exg/msg/cdr.hpp"

namespace exg::dds {

// Takes every available sample of `reader` and calls read(CdrReader over its
// payload) for each valid one, in order. Cyclone has validated the payload and put
// it in this machine's byte order when it received it. A sample `read` refuses is
// dropped with a warning naming `type_name`, `topic` and the reader's reason.
// @throws DdsError when the take fails; whatever `read` throws (every sample taken
// is released first).
void take_cdr(dds_entity_t reader, const std::string& topic, const char* type_name,
              const std::function<bool(msg::CdrReader&)>& read);

}  // namespace exg::dds
