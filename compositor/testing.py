"""pytest plugin for golden-image tests of compositor chains (see README)."""
