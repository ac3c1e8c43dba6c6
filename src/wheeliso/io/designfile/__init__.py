"""Design files in: the schema of every table, its parsers and the resolved-design writer."""
