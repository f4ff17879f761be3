launch:
  - arg: {name: x, default: "1"}
  - container:
      name: c
      respawn: $(var x)
      components:
        - {type: a::B, name: b, params: {p: $(var x), q: [1, 2], r: {s: 3}}, remaps: {t: exg/u}, state: active}
  - group:
      namespace: ns
      launch:
        - executable: {name: e, cmd: [echo, $(env HOME /)], env: {K: V}}
