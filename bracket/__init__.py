"""bracket stage."""
