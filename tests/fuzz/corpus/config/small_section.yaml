model.hidden=64
model: {hidden: 128, blocks: 2, heads: 4}
train: {batch_size: 4, steps: 5}
data: {mirror_pairs: {LeftArm: RightArm}}
