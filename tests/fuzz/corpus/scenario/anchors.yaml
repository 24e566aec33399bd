a: &x [1, 2]
b: *x
c: {d: *x}
