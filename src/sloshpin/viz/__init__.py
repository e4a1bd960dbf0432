"""Drawing results: PNG plots (plots) and HTML animations (html). Reads a Result; nothing
below this package imports it."""
