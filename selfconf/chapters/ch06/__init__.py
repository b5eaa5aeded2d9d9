"""Chapter 6: the DRL switching block, NAF trained to switch the ISM structure of Chapter 5."""
