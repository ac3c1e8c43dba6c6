"""The output folder: every file wheeliso writes, written safely inside it (docs/outputs.md)."""
