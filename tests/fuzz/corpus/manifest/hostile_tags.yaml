name: !!binary aGVsbG8=
version: !!float 1
chunk_size: !!int "7"
extra: !custom {a: 1}
