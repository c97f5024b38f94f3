# Invalid: the top level is a string, not a map.
just a string
