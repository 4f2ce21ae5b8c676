# marblebot-mapgen: see tools/mapgen/README
