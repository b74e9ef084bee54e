"""Studies built on the pipeline: the quarter truck of report Chapter 6, ..."""
