"""Quality measures (shared/DESIGN.md, section 5) and the report blocks."""
