"""The assembled wheel: every part placed, the bodies the checks sweep and measure."""
