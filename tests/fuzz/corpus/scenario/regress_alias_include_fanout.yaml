#set rground: {height: 0 m}
objects:
  - name: cube
    shape: box
    class: building
    base: ["[", 0 ft, 0 ft, ~]
    size: [66 ft, {choice: {guidance: {uniform: {key: ~}}}}, 66 ft]
benchmark:
  start: [42.1 s, 0 ft, {a: &1 {center: {d: {center: {a: &2 {center: {a: &3 {size: {t: nan m}}, b: *3, c: {center: {d: {center: {a: &4 {center: {a: &5 {size: {t: nan m, name: [42.1 s, 0 ft, {a: &6 {center: {d: {center: {a: &7 {center: {a: &8 [!<!1> ""], b: *8, c: {center: {d: {center: {a: &9 {center: {a: &10 {uniform: {extends: scenes/village.yaml}}, b: *10, c: -.inf}, events: {extends: base.yaml, events: ~, scene: scenes/village.yaml, start: "&a"}}, b: *9, c: {d: *9}}}}}}, events: {extends: base.yaml, events: 1 ft, scene: scenes/village.yaml}}, b: *7, c: {d: *7}}}}}, b: *6, c: {d: *6}}]}}, b: *5, c: {}}, events: {extends: base.yaml, events: ~, scene: scenes/village.yaml, start: "&a"}}, b: *4, c: {d: *4}}}}}}, events: {extends: base.yaml, events: ~, scene: scenes/village.yaml}}, b: *2, c: {d: *2}}}}}, b: *1, c: {d: *1}}]
  goal: [{size: {step: {uniform: {values: {height: {terrain: {guidance: {plugin: {combine: {count: {benchmark: {classes: {objects: {plugin: {height: {file: {mission: {values: {class: 33 ft}}}}}}}}}}}}}}}}}}}, 1 ft, 33 ft]
  clearance_horizontal: 25 ft
  clearance_vertical: 19.8 ft
  published_baseline: 42.1 s
