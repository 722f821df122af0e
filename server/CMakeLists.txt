# sleighd: the server core (no DDS), its DDS adapter and main. Filled in by the next commits.
