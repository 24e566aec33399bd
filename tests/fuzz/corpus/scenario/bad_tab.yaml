run:
	duration: 3
