"""Import of JSBSim aircraft XML into decks."""
