launch:
  - include: {file: $(dirname)/nope.yaml}
  - arg: {name: 3}
