"""Files: scenario files in (schema, scenario), result files out (files)."""
