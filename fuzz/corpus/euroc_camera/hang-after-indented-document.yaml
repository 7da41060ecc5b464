 s:]
caS
-2son: [75[[[:0o