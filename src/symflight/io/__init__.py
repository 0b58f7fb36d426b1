"""Input and output at the edges: decks, schemas, YAML, units, plausibility, deck writing,
``.mat`` files and JSON records (plain Python; no CasADi)."""
