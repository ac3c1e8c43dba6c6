"""Design criteria and studies."""
