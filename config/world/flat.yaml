# Flat ground at z = 0.
kind: flat
