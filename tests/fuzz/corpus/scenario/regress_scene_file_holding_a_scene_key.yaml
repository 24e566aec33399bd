{scene: base.yaml}
