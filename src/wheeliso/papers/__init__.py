"""Reference papers reproduced by wheeliso, with their printed values."""
