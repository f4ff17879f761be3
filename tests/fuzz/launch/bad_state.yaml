launch:
  - container: {name: c, components: [{type: a::B, name: b, state: sideways}]}
