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
      while IPL-AWAC reached 100% by 20-50k. We tested one hypothesis per job, each changing one thing
      from the paper's settings (paper-scale dataset, 2x64 networks, 4,000 queries, seeds 1-3, 10
      evaluation episodes every 5,000 steps, 50k steps unless the row says otherwise); the table is the
      measurement. (1) Given the paper's 200,000 steps, oracle IQL with the paper's settings learns the
      task: first success at 75k, 100% best and 90% at the end. Every earlier test stopped before it
      starts. (2) At 50k nothing on the actor's side changes that: β 0.1 (nearly uniform AWR weights, the
      same as scaling the rewards by 1/40) and no cosine learning-rate schedule both stay at 0%. In IQL the
      Q- and value networks never see the policy, so these rows have the very same Q (305 at 50k, still
      rising: 361 at 200k); the actor can only be as good as what that Q says at the time. (3) The AWR
      weights are not degenerate in a way that explains it: IPL-AWAC, which learns, has as many weights
      at the clip and below 0.01. (4) Behaviour cloning of the same windows reaches 63% by 50k, so early
      in training IQL's advantage weighting is worse than no weighting on this data. Not isolated: β 0.1
      is near-uniform weighting yet stays at 0% where BC does not; the two still differ in the cosine
      schedule, which anneals over the job's 50k steps here (the 200k row has the paper's schedule). We
      found no defect in the update, which follows the official PreferenceIQL step (value, actor, critic;
      V(s') from the online value net; the same windows as IPL). So on this data IQL is slow, not broken,
      and the paper-scale MR runs of Table 6 (200k steps) are a fair test of MR.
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
