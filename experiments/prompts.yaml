# The prompt ablation (paper "Prompt of Social Agent System"): baseline, stepwise, full, each
# run's directions judged by an LLM (layout plausibility, behaviour appropriateness). Needs an
# OpenAI-compatible endpoint: set agent.base_url (and agent.model) below or with --set in
# `set`; every reply is cached under <run.dir>/llm_cache, so a re-run costs nothing.
sweep:
  name: prompts
  config: ../configs/quickstart.yaml
  set: [infer.video=false, agent.backend=openai, agent.base_url=http://127.0.0.1:8080/v1]
  judge: true
  judge_set: [agent.prompt_variant=full]
  axes:
    - key: agent.prompt_variant
      values: [baseline, stepwise, full]
