# "What we found": investigations of results that differ from the paper, shown on the artifact page
# named by `page` (ipl/site/findings.py). The numbers are never typed here: `evidence.file` is the data
# file the page shows, made by `evidence.command` from committed run folders; `text` says what the
# measurements mean and is written by a person from them.
findings:
  - id: drawer-open-iql
    page: table6
    title: "Drawer-open: the IQL side (MR, oracle IQL) starts late, not never"
    text: >-
      At 40-60k steps MR and oracle IQL (true reward) had 0% success on drawer-open at every evaluation,
      while IPL-AWAC reached 100% by 20-50k, so we tested one hypothesis per job, changing one thing from
      the paper's settings (paper-scale dataset, 2x64 networks, 4,000 queries, seeds 1-3, 10 evaluation
      episodes every 5,000 steps). The table below is the measurement. (1) More steps: oracle IQL with the
      paper's settings, trained for the paper's 200,000 steps, succeeds for the first time at 75-105k steps
      and two of three seeds are at 100% by 120k; every earlier test stopped before that. Its Q-values are
      still climbing at 50k (the true reward is up to 10 per step, so with γ = 0.99 Q approaches several
      hundred), which the slowly tracking target network and expectile value have to catch up with.
      (2) The AWR weights are not the cause: IPL-AWAC, which learns, has as many weights at the clip
      (about 11%) and below 0.01 (about 30%) as oracle IQL; and oracle IQL with β = 0.1, where the weights
      are nearly uniform (the same as scaling the rewards by 1/40), still has 0% at 50k. (3) We found no
      defect: the update follows the official PreferenceIQL step (value, actor, critic; V(s′) from the
      online value net; the same windows as IPL). So on this data IQL is slow rather than broken, and the
      paper-scale MR runs of Table 6 (200k steps) are a fair test of MR; the 40-60k observations were
      not. With stop-at-first-success and 50k-step jobs the cosine schedule of the actor's learning rate
      anneals over 50k, faster than in the paper's 200k runs; the 200k row has the paper's schedule.
    evidence:
      file: results/diagnostics/drawer-open-iql/summary.csv
      command: python bench/diagnose_drawer_open.py
      columns:
        hypothesis: Hypothesis
        what: What changes from the paper's settings
        seeds: Seeds
        steps: Steps
        first_success_step: First success (step)
        max_success_mean: Best success, mean of seeds (%)
        final_success_rate: Final success (%)
        final_diag_weight_at_clip: AWR weights at the clip (last eval.)
        final_diag_weight_below_0.01: AWR weights below 0.01 (last eval.)
        final_diag_q: Q of the data (last eval.)
        final_diag_start_value: Value of the start states (last eval.)
