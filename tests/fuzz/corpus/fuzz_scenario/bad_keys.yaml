controller:
  kd: 1.5
foo: [1,2]
