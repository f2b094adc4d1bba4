"""The terminal chat (`dialog-agent chat`): the scene, simulated pointing, the dialog."""
