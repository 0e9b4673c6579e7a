# The agent ablation (paper "Architecture of Social Agent System" and the fine-grained DCA
# ablation): the full system, without the Dynamic Controller, without each predictor, and
# without the director at all.
sweep:
  name: agent
  config: ../configs/quickstart.yaml
  set: [infer.video=false]
  axes:
    - name: agent
      variants:
        full: []
        w/o DCA: [agent.dynamic_controller=false]
        w/o gaze: [agent.gaze_predictor=false]
        w/o gesture sync: [agent.gesture_predictor=false]
        w/o spatial: [agent.spatial_predictor=false]
        w/o scene designer: [agent.scene_designer=false]
