# The paper's comparison (its main table and the τ ablation) for the quickstart's model: the
# generator without an agent (placed as each test session's people stood, infer.data_layout), the
# Scene Designer only (w/o DCA), the full director (the offline
# rules; τ = 80%, the default), the full director through the OpenAI-compatible path (scripted
# replies from scripts/llm_server.py on 127.0.0.1:18734, experiments/llm_director_replies.json),
# and τ = 100% and 50%. Every run generates the test split as `generate --split test` does and
# evaluates it; report.md and paper_table.json hold the table with the real motion's rows.
#
#   scripts/llm_server.py --replies experiments/llm_director_replies.json --port 18734 &
#   build/app/socialagent sweep --config experiments/paper_table.yaml
#
# (scripts/quickstart.sh does both.) Needs the quickstart's trained checkpoint.
sweep:
  name: paper_table
  config: ../configs/quickstart.yaml
  out: runs/quickstart/paper_table
  set: [infer.video=false]
  seeds: [0]
  axes:
    - name: system
      variants:
        generator: [agent.enabled=false]
        w/o DCA: [agent.dynamic_controller=false]
        director: []  # the rules, tau 0.8 (configs' default)
        director (LLM):
          [agent.backend=openai, "agent.base_url=http://127.0.0.1:18734/v1", agent.cache=false,
           agent.model=scripted]
        director tau=1.0: [infer.tau=1.0]
        director tau=0.5: [infer.tau=0.5]
