name: a
name: b
version: "1"
version: "2"
