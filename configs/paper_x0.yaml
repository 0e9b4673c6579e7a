# The paper's model sizes and training settings with the objective that learns at a small
# budget: the network predicts the clean motion x0 (as MDM and EDGE do) with auxiliary losses
# on it, EMA weights for sampling and a decoded root (see configs/small.yaml and the README's
# "Objectives" table for the measurements behind each choice).
base: paper.yaml
run:
  name: paper_x0
diffusion:
  prediction: x0
