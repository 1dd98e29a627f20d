# expect: too_many_instances.yaml:71:3: error: behavior 'pull64' is the 65th instance of plugin behavior 'gravity' (expected at most 64 per scene: merge instances with equal properties)
scene:
  dimensions: 2
  end: 1
  particle_spacing: 0.1
behaviors:
  pull0: {plugin: gravity}
  pull1: {plugin: gravity}
  pull2: {plugin: gravity}
  pull3: {plugin: gravity}
  pull4: {plugin: gravity}
  pull5: {plugin: gravity}
  pull6: {plugin: gravity}
  pull7: {plugin: gravity}
  pull8: {plugin: gravity}
  pull9: {plugin: gravity}
  pull10: {plugin: gravity}
  pull11: {plugin: gravity}
  pull12: {plugin: gravity}
  pull13: {plugin: gravity}
  pull14: {plugin: gravity}
  pull15: {plugin: gravity}
  pull16: {plugin: gravity}
  pull17: {plugin: gravity}
  pull18: {plugin: gravity}
  pull19: {plugin: gravity}
  pull20: {plugin: gravity}
  pull21: {plugin: gravity}
  pull22: {plugin: gravity}
  pull23: {plugin: gravity}
  pull24: {plugin: gravity}
  pull25: {plugin: gravity}
  pull26: {plugin: gravity}
  pull27: {plugin: gravity}
  pull28: {plugin: gravity}
  pull29: {plugin: gravity}
  pull30: {plugin: gravity}
  pull31: {plugin: gravity}
  pull32: {plugin: gravity}
  pull33: {plugin: gravity}
  pull34: {plugin: gravity}
  pull35: {plugin: gravity}
  pull36: {plugin: gravity}
  pull37: {plugin: gravity}
  pull38: {plugin: gravity}
  pull39: {plugin: gravity}
  pull40: {plugin: gravity}
  pull41: {plugin: gravity}
  pull42: {plugin: gravity}
  pull43: {plugin: gravity}
  pull44: {plugin: gravity}
  pull45: {plugin: gravity}
  pull46: {plugin: gravity}
  pull47: {plugin: gravity}
  pull48: {plugin: gravity}
  pull49: {plugin: gravity}
  pull50: {plugin: gravity}
  pull51: {plugin: gravity}
  pull52: {plugin: gravity}
  pull53: {plugin: gravity}
  pull54: {plugin: gravity}
  pull55: {plugin: gravity}
  pull56: {plugin: gravity}
  pull57: {plugin: gravity}
  pull58: {plugin: gravity}
  pull59: {plugin: gravity}
  pull60: {plugin: gravity}
  pull61: {plugin: gravity}
  pull62: {plugin: gravity}
  pull63: {plugin: gravity}
  pull64: {plugin: gravity}
sets:
  block:
    shape: {box: {min: [0, 0], max: [0.4, 0.4]}}
    behaviors: [pull0]
