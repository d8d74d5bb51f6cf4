model:
	bodies: {}
