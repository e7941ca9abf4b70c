"""Example t2a plugin: a generator of stepped pyramids."""
