# Invalid: an empty file.
