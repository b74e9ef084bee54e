"""Post-processing and result files: statistics, tables, atomic writers."""
