base: &b {name: x}
<<: *b
name: y
