name: fixture
length_unit: cm
fps: 30
sessions:
  - id: s00
    split: train
    transcript: s00_words.json
    people:
      - {bvh: s00_a.bvh, audio: s00_a.wav, states: s00_a_states.csv}
      - {bvh: s00_b.bvh, audio: s00_b.wav, audio_channel: 0}
