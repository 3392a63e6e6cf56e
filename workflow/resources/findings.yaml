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
  - id: drawer-open-paper-500
    page: table6
    title: "Drawer-open at the paper's protocol, 500 queries: IPL-AWAC above both MR networks, as in the paper"
    text: >-
      The first paper-scale cells (200k steps, 5 seeds, 20 evaluation episodes every 2,500 steps; the table
      below is the measurement). IPL-AWAC 2x64 reaches its best checkpoint, 88% (mean of 5 seeds), at 65k
      steps, against the paper's 89.8 ± 11.3; after that its curve declines, to 47% at 200k. The paper's
      statistic is the best checkpoint, so the table does not show the decline, but a reader choosing a
      stopping point should know it. MR 2x64 does not succeed before 52,500 steps on any seed (the IQL side
      starts late, as the diagnosis above found), then reaches 42 ± 32% at 165k: higher than the paper's
      13.4 ± 19.0, but with 5 seeds that spread the difference is not significant. MR 2x35 never succeeds in
      200k steps on any of its 5 seeds (0%, against the paper's 13.4 ± 13.9: not significant either, since
      the paper's own seeds spread that far). IPL-AWAC is above MR 2x64 by 46 points (Welch interval +2 to
      +90) and above MR 2x35 by 88 (+68 to +108; the claim table above): at 500 queries the paper's
      ordering holds. The data carry the signal the labels need: 99% of the expert block's episodes
      succeed, the first 500 labels are balanced (45% / 55%), and 33% of those pairs have exactly one
      segment with a success (the data report below).
    evidence:
      file: results/paper/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper finished_only=True
      where: {task: drawer-open-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Ours, best checkpoint (%)
        paper_stat_std: Std over seeds
        paper_stat_step: At step
        final_mean: Ours at 200k (%)
        paper_mean: Paper (%)
        paper_std: Paper std
        verdict: Verdict
  - id: drawer-open-ipl-awac-paper
    page: table6
    title: "Drawer-open IPL-AWAC at the paper's protocol, all four query sizes: the paper's numbers, from policies that do not stay there"
    text: >-
      All 20 drawer-open IPL-AWAC 2x64 runs (4 query sizes x 5 seeds, 200k steps, 20 evaluation episodes
      every 2,500 steps; the table below is the measurement). With the paper's statistic, the best
      checkpoint of the mean over seeds, every cell is close to the paper's: 88, 87, 85 and 95% at 500, 1,000,
      2,000 and 4,000 queries against 89.8, 93.2, 99.5 and 95.5. The 4,000-query cell agrees (difference
      -0.5, Welch interval -11 to +10); the other three are inconclusive, because our seeds spread more than
      the paper's (at 2,000 queries one seed was at 25% when the other four were at 100%), and none differs.
      Every one of the 20 runs reaches 100% at some checkpoint, the first successes come at 5-27.5k steps,
      and none stays there: the mean over seeds at 200k is 47, 68, 55 and 70%. After first reaching 100%,
      16 of the 20 runs fall back to 0% at a later evaluation, and 16 move by 80 points or more between two
      evaluations 2,500 steps apart (far beyond the ±11-point sampling noise of 20 episodes at 50%): the
      policy itself changes. So the paper's maximum-over-checkpoints statistic
      picks a peak of an oscillating curve; the final-checkpoint column is the number a user who cannot pick
      the checkpoint by its test success would get. The q500 cell was trained twice, at 84ea725 (with an
      uncommitted results file) and at clean eb17de6: every column of the two runs' curves is bit-identical.
    evidence:
      file: results/paper/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper finished_only=True
      where: {task: drawer-open-v3, method: ipl_awac}
      require: [paper_stat_mean]
      columns:
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Ours, best checkpoint (%)
        paper_stat_std: Std over seeds
        paper_stat_step: At step
        iqm: IQM there (%)
        final_mean: Ours at 200k (%)
        final_std: Std at 200k
        paper_mean: Paper (%)
        paper_std: Paper std
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: drawer-open-mr-paper
    page: table6
    title: "Drawer-open MR at the paper's protocol: the 2x35 network almost never succeeds, the 2x64 one is at the paper's numbers"
    text: >-
      All 40 drawer-open MR runs (2 networks x 4 query sizes x 5 seeds, 200k steps; the table below is
      the measurement). MR 2x35 has 0% at every evaluation of 19 of its 20 runs; the one exception (4,000
      queries, seed 2) succeeds from 77.5k steps on and peaks at 70%, so that cell's best checkpoint is 14%.
      The paper reports 13.4-18.4% with spreads of 13.9-25.6 over its 5 seeds, too wide for 5 of ours to
      call any of the four cells a difference (inconclusive); taken together, 1 run in 20 against a paper
      mean of about 15% suggests our 2x35 is somewhat weaker than the paper's, which this table cannot
      settle. MR 2x64 is at the paper's numbers: 42, 61, 61 and 65% at 500, 1,000, 2,000 and 4,000 queries
      against 13.4, 57.1, 54.5 and 78.8 (all inconclusive, with spreads of 32-39 points over our seeds).
      Its runs start late, as the diagnosis above found (first successes at 45-122.5k steps), and 1 of its
      20 runs never succeeds. The paper's finding that the wider network does better on drawer-open holds
      in all four query sizes.
    evidence:
      file: results/paper/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper finished_only=True
      where: {task: drawer-open-v3, method: mr_iql}
      require: [paper_stat_mean]
      columns:
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Ours, best checkpoint (%)
        paper_stat_std: Std over seeds
        paper_stat_step: At step
        final_mean: Ours at 200k (%)
        paper_mean: Paper (%)
        paper_std: Paper std
        verdict: Verdict
  - id: drawer-open-paper-complete
    page: table6
    title: "Drawer-open at the paper's protocol, complete: no cell differs, and IPL-AWAC is at or above MR in all eight comparisons"
    text: >-
      All 60 drawer-open runs of Table 6 at the paper's protocol (12 cells of 5 seeds, 200k steps,
      trained at one clean revision, eb17de6, in fp32 with evaluation episodes ended at their first success;
      the table below is the cells' verdicts, and the claim check above compares the methods). Verdicts: 1 cell
      agrees (IPL-AWAC at 4,000 queries), 11 are inconclusive, none differs; with 5 seeds a side and
      the spreads of both papers' seeds, most cells cannot be told from the paper's in either direction.
      The paper's claim for this task is that IPL-AWAC 2x64 is at or above MR 2x64 and MR 2x35. It holds:
      IPL-AWAC is above MR 2x35 at every query size (by 81-88 points) and above MR 2x64 at 500 queries
      (+46); against MR 2x64 at 1,000, 2,000 and 4,000 queries it is 24-30 points higher, but the Welch
      intervals include 0, so those three are level. The paper has the same eight comparisons as 7 above
      and 1 level: our MR 2x64 is as good as the paper's and our IPL-AWAC seeds spread more, so three of
      its "above" become "level" here, and none becomes "below". Cost: the 12 jobs took 9.5 CPU-hours
      as measured by their benchmark files (two of them resumed from a checkpoint and are timed from the
      resume on), 0.86x what bench/run.py projected for the same steps (IPL-AWAC 0.99x, MR 0.81-0.82x);
      40-73 min wall-clock per job with both cores training.
    evidence:
      file: results/paper/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper finished_only=True
      where: {task: drawer-open-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Ours, best checkpoint (%)
        paper_mean: Paper (%)
        diff: Difference
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: sweep-into-paper
    page: table6
    title: "Sweep-into at the paper's protocol, complete: two cells differ, in opposite directions, and IPL-AWAC is at or above MR in all eight comparisons"
    text: >-
      All 60 sweep-into runs of Table 6 at the paper's protocol (12 cells of 5 seeds, 200k steps,
      trained at the same clean revision as drawer-open, eb17de6, fp32, evaluation episodes ended at
      their first success). Verdicts: 3 cells agree (MR 2x35 at 500 queries, MR 2x64 at 4,000, IPL-AWAC at
      500), 7 are inconclusive, 2 differ, one in each direction: MR 2x64 at 1,000 queries is below the
      paper (36% against 55.8%) and MR 2x35 at 4,000 queries is above it (47% against 35.9%). Across the 12
      cells our values are 2.5 points below the paper's on average, and the 10 other cells include the
      paper's value in their difference interval. Our MR 2x64 stays at 36-40% from 500 to 2,000 queries and
      reaches the paper at 4,000, while the paper's own row jumps from 31.1 to 55.8 between 500 and 1,000;
      our MR 2x35 rises to 47% at 4,000 where the paper's falls to 35.9. With 12 cells each tested at 95%,
      two or more false "differs" have a 12% chance (1 - 0.95^12 - 12 x 0.05 x 0.95^11). Two differing cells
      met the rule we set after the first one (investigate a task that differs in more than one cell), so
      item 6's three checks were made on sweep-into (the entries below: its data, the official code's
      hyperparameters on the two cells, MetaWorld v3 against v2); none explains them away. The
      paper's claim, IPL-AWAC 2x64 at or above MR 2x64 and MR 2x35, holds in all 8 comparisons (the claim
      check above): above MR 2x64 at 1,000 and 2,000 queries and above MR 2x35 at 2,000; level in the other
      five; below in none. The paper has the same eight as 3 above (MR 2x35 at 1,000, 2,000 and 4,000) and
      5 level. Cost: 8.8 CPU-hours as measured by the 12 jobs' benchmark files (five of them were resumed
      from a checkpoint and are timed from the resume on), 0.96x what bench/run.py projected for the same
      steps (IPL-AWAC 1.19x, MR 2x35 0.89x, MR 2x64 0.87x); 50-67 min wall-clock per whole job with both
      cores training.
    evidence:
      file: results/paper/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper finished_only=True
      where: {task: sweep-into-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Ours, best checkpoint (%)
        paper_mean: Paper (%)
        diff: Difference
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: sweep-into-official-variant
    page: table6
    title: "Sweep-into with the official code's hyperparameters: the two differing cells move by 3 and 5 points, and MR 2x64 at 1,000 queries still differs"
    text: >-
      Item 6's hyperparameter check, run on sweep-into's two differing cells rather than at 500 and 4,000
      queries for every method, because the question is whether the official code's values explain those
      cells, and no IPL-AWAC cell differs. The official variant (`--config variant=official`; for MR it
      changes only β, 4 to 3, and the expectile, 0.7 to 0.75) trained the same 5 seeds on the same dataset
      at the same clean revision (eb17de6), and its table is kept apart from the published one
      (results/paper/variant-official/). MR 2x64 at 1,000 queries reaches 39% (the paper's variant here:
      36%), still below the paper's 55.8% with an interval that excludes 0: the shortfall is not the
      paper-versus-code hyperparameters. MR 2x35 at 4,000 queries reaches 42% (the paper's variant: 47%),
      now inconclusive against the paper's 35.9% because its seeds spread more (16 against 7 points); the
      two variants are within each other's spread, so this cell's excess is not the hyperparameters either.
      Both remain reported as measured. With the data check (the data report's entry below: sweep-into's
      pairs rarely contain a success) and the environment check (v3's physics, not its task definitions,
      differ from v2), what is left untested is the paper's own v2 data, which needs the released files
      (`data_source: official`). Cost: 2.2 CPU-hours (3,458 and 4,494 CPU-s by the jobs' benchmark files).
    evidence:
      file: results/paper/variant-official/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper variant=official finished_only=True
      where: {task: sweep-into-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Official variant, best checkpoint (%)
        paper_stat_std: Std
        final_mean: At 200k (%)
        paper_mean: Paper (%)
        diff: Difference
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: button-press-paper
    page: table6
    title: "Button-press at the paper's protocol, complete: seven cells differ, all above the paper, and IPL-AWAC is level with MR in all eight comparisons"
    text: >-
      All 60 button-press runs of Table 6 at the paper's protocol (12 cells of 5 seeds, 200k steps,
      trained at the same clean revision as drawer-open and sweep-into, eb17de6, fp32, evaluation episodes
      ended at their first success). Verdicts: 2 cells agree (MR 2x35 and IPL-AWAC at 4,000 queries), 3 are
      inconclusive (MR 2x35 at 2,000, IPL-AWAC at 1,000 and 2,000), 7 differ, every one above the paper:
      MR 2x35 at 500 and 1,000 queries (91% and 100% against 73.9% and 86.8%), MR 2x64 at all four query
      sizes (95% and 100%, 100%, 100% against 54.2%, 42.6%, 67.1%, 43.4%) and IPL-AWAC at 500 (100% against
      65.8%). No cell is below the paper; across the 12 our values are 25.6 points above it on average. At
      the best checkpoint all three methods reach 100% from 1,000 queries on, and at 200k steps they are
      92-100% from 1,000 on too, so on our v3 data the task is close to solved by every method: the
      paper's MR 2x64 row, which goes down and up between 43% and 67% with query size, is not reproduced.
      Seven differing cells of 12 are far more than chance gives (two or more have a 12% chance at 95%),
      so item 6's checks apply: the data check (the entry below: success is a frequent, clear signal in
      button-press's pairs, 41-42% of them have exactly one successful segment) and the environment check
      (MetaWorld v3 against v2, further below) are made; the hyperparameter check, the official variant on
      the cells that differ at 500 queries (the only query size where all three methods' cells differ),
      is run on all three (the next entry): it does not bring them down. The paper's claim, IPL-AWAC 2x64 at or above MR
      2x64 and MR 2x35, holds in all 8 comparisons (the claim check above): all 8 are level, none below,
      because all three methods are at or near the ceiling; the paper has the same eight as 1 above (MR
      2x64 at 4,000 queries) and 7 level. Cost: 12.9 CPU-hours as measured by the 12 jobs' benchmark files
      (two of them resumed from a checkpoint and are timed from the resume on), 1.34x what bench/run.py
      projected for the same steps, because the pieces ran on three CPU types: the 8 jobs on the Xeon the
      projection was measured on took 6.0 CPU-hours, 0.98x their projection (IPL-AWAC 1.13-1.20x, MR
      0.86-0.99x); MR 2x35 and IPL-AWAC at 4,000 queries, on a Zen 1 EPYC, 2.27x and 3.33x; MR 2x64 at 2,000
      and 4,000 queries, on a Zen 4 EPYC, 1.47x each (5,798 and 5,802 CPU-s, 100 min wall-clock per job with
      both cores training).
    evidence:
      file: results/paper/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper finished_only=True
      where: {task: button-press-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Ours, best checkpoint (%)
        final_mean: At 200k (%)
        paper_mean: Paper (%)
        diff: Difference
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: button-press-official-variant
    page: table6
    title: "Button-press with the official code's hyperparameters: all three cells at 500 queries stay above the paper"
    text: >-
      Item 6's hyperparameter check on button-press, run on the three cells that differ at 500 queries,
      the only query size where all three methods differ (all above the paper). The official variant
      (`--config variant=official`: for MR β 4 to 3 and the expectile 0.7 to 0.75; for IPL-AWAC also λ 0.5
      to 0.0625 and two critics instead of one) trained the same 5 seeds on the same dataset at the same
      clean revision (eb17de6), and its table is kept apart from the published one
      (results/paper/variant-official/). At the best checkpoint, the statistic compared with the paper,
      nothing moves: MR 2x35 reaches 96% (the paper's variant here: 91%) against the paper's 73.9%, MR 2x64
      95% (the paper's variant: 95%) against 54.2%, IPL-AWAC 100% (the paper's variant: 100%) against
      65.8%, all three still differing by more than their intervals. At 200k steps MR 2x64 and IPL-AWAC are
      higher than with the paper's values (80% against 64%, 94% against 81%) and MR 2x35 lower (80% against
      91%). So the paper-versus-code hyperparameters do not explain why button-press is near the ceiling
      here. With the data check (pairs with a successful segment are frequent) and the environment check
      (v3 against v2) made, what is left untested is the paper's own v2 data (`data_source: official`,
      which needs the released files). All three cells remain reported as measured. Cost: 5,430 CPU-s for
      IPL-AWAC and 5,906 for MR 2x64 by the jobs' benchmark files, 105 and 112 min wall-clock side by side
      on a Zen 4 EPYC (a test run shared the cores for 25 min); MR 2x35's job was stopped at a session's
      end and resumed from its checkpoint at step 162,500, so its benchmark file covers only the resumed
      part (960 CPU-s), and its meta.json gives 4,431 s of training and evaluation over the whole run: about
      4.4 CPU-hours for the three.
    evidence:
      file: results/paper/variant-official/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper variant=official finished_only=True
      where: {task: button-press-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Official variant, best checkpoint (%)
        paper_stat_std: Std
        final_mean: At 200k (%)
        paper_mean: Paper (%)
        diff: Difference
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: plate-slide-paper
    page: table6
    title: "Plate-slide at the paper's protocol, complete: three cells differ, all above the paper, and IPL-AWAC is level with MR in all eight comparisons"
    text: >-
      All 60 plate-slide runs of Table 6 at the paper's protocol (12 cells of 5 seeds, 200k steps,
      trained at the same clean revision as the other three tasks, eb17de6, fp32, evaluation episodes
      ended at their first success; nine cells ran on a Zen 4 EPYC and three on a Zen 5 EPYC, as their run
      commits say). Verdicts: 7 cells agree (MR 2x35 at 500 and 2,000 queries, MR 2x64 at 500, 1,000 and
      2,000, IPL-AWAC at 500 and 4,000), 2 are inconclusive (MR 2x64 at 4,000, 59% against 48.5%; IPL-AWAC
      at 1,000, 57% against 49.4%), 3 differ, all above the paper: MR 2x35 at 1,000 and 4,000 queries (59%
      and 58% against 51.1% and 48.9%) and IPL-AWAC at 2,000 (62% against 45.2%). No cell is below the
      paper; across the 12 our values are 6.7 points above it on average. Every cell is between 53% and 62%
      at the best checkpoint, as the paper's are between 45% and 55%: every method learns the task to
      about half success at every query size, with no trend in query size, in both. Three or more false
      "differs" among 12 cells at 95% have a 2% chance, so item 6's checks were made: the data check (the
      entry below: successes are frequent in the pairs, and 7-8% of them are exact ties, which only
      plate-slide has), the environment check (MetaWorld v3 against v2, further below) and the
      hyperparameter check on MR 2x35 at 4,000 queries (the next entry), which leaves that cell where it
      was. The differences are moderate (8-17 points, against button-press's 25.6 on average) and remain
      reported as measured. The paper's claim, IPL-AWAC 2x64 at or above MR 2x64 and MR 2x35, holds in all
      8 comparisons (the claim check above): all 8 are level, none below; the paper has the same eight
      level too. Cost: 13.5 CPU-hours as measured by the 12 jobs' benchmark files (four were resumed from a
      checkpoint and are timed from the resume on), 1.47x what bench/run.py projected on the Xeon for the
      same steps (IPL-AWAC 1.60x, MR 2x35 1.59x, MR 2x64 1.35x). On the Zen 4 a 5-seed MR 2x64 job took
      7,116-7,205 CPU-s (2 h wall-clock with both cores training); on the Zen 5 4,148-4,156 CPU-s (71 min)
      and IPL-AWAC at 4,000 queries 3,146 CPU-s (54 min).
    evidence:
      file: results/paper/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper finished_only=True
      where: {task: plate-slide-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Ours, best checkpoint (%)
        final_mean: At 200k (%)
        paper_mean: Paper (%)
        diff: Difference
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: plate-slide-official-variant
    page: table6
    title: "Plate-slide with the official code's hyperparameters: MR 2x35 at 4,000 queries moves by one point and still differs"
    text: >-
      Item 6's hyperparameter check on plate-slide, run on MR 2x35 at 4,000 queries, the differing cell
      whose interval is farthest from 0 among the MR cells, rather than at 500 and 4,000 for every method:
      the differences are moderate, and the question is whether the official code's values explain a
      differing cell. The official variant (`--config variant=official`; for MR it changes only β, 4 to 3,
      and the expectile, 0.7 to 0.75) trained the same 5 seeds on the same dataset at the same clean
      revision (eb17de6), on a Zen 5 EPYC, and its table is kept apart from the published one
      (results/paper/variant-official/). It reaches 57% at the best checkpoint (the paper's variant here:
      58%), std 4.0, against the paper's 48.9%: it still differs, with an interval of 2.1 to 14.1 points.
      At 200k steps it is at 50% (the paper's variant: 54%). So the paper-versus-code hyperparameters do
      not explain this cell. The two other differing cells (MR 2x35 at 1,000 queries, IPL-AWAC at 2,000,
      where the official IPL-AWAC also changes λ and the critics) are not run with the official variant:
      the one MR check moved nothing, as on sweep-into and button-press. Cost: 3,117 CPU-s by the job's
      benchmark file, 53 min wall-clock beside another training job.
    evidence:
      file: results/paper/variant-official/table6.csv
      command: snakemake --cores 2 results/table6.csv --config scale=paper variant=official finished_only=True
      where: {task: plate-slide-v3}
      require: [paper_stat_mean]
      columns:
        method: Method
        arch: Network
        query_size: Queries
        n_seeds: Seeds
        paper_stat_mean: Official variant, best checkpoint (%)
        paper_stat_std: Std
        final_mean: At 200k (%)
        paper_mean: Paper (%)
        diff: Difference
        diff_ci_low: Difference, 95% low
        diff_ci_high: Difference, 95% high
        verdict: Verdict
  - id: sweep-into-data
    page: table6
    title: "Sweep-into's preference pairs rarely contain a success"
    text: >-
      From the data report (below; the table here is its sweep-into rows): on sweep-into only about 6% of
      the segments in the first q pairs contain a success, and about 11% of the pairs have exactly one
      successful segment, against 22% and 33-36% on drawer-open and 30% and 40-42% on button-press and
      plate-slide. The expert block itself succeeds in 89% of its episodes but is flagged successful on only
      13% of its steps: the success comes late in an episode, and a 25-step segment seldom covers it. Its
      labels still follow the dense reward (balanced, 50% / 50% at 4,000 queries), so methods learn from
      reward shape more than from success here. A sweep-into cell that differs from the paper should be read
      with this in mind; we have not yet run the paper's released v2 files to compare.
    evidence:
      file: results/paper/data_labels.csv
      command: snakemake --cores 2 results/paper/data_blocks.csv --config scale=paper
      where: {task: sweep-into-v3}
      columns:
        query_size: Queries
        prefer_second_pct: Prefer the 2nd (%)
        prefer_first_pct: Prefer the 1st (%)
        tie_pct: Ties (%)
        segments_with_success_pct: Segments with a success (%)
        pairs_with_one_success_pct: Pairs with exactly one successful segment (%)
  - id: button-press-data
    page: table6
    title: "Button-press's preference pairs often contain a success, and its expert succeeds early"
    text: >-
      Item 6's data check for button-press, from the data report (the table here is its button-press rows).
      The expert block succeeds in all 100 of its episodes and is flagged successful on 82% of its steps:
      the button is pressed early in an episode and stays pressed. So about 30% of the 25-step segments in
      the first q pairs contain a success and 41-42% of the pairs have exactly one successful segment, the
      most of the four Table 6 tasks with plate-slide and five times sweep-into's share. Labels are
      balanced (51% / 49% at 4,000 queries, no ties). Success is a frequent and clear signal in these
      pairs, at every query size, which fits the button-press cells that come out above the paper: a method
      has an easy target here. Whether the paper's v2 data were as rich in successes is not known from the
      paper; its released files (`data_source: official`) would tell.
    evidence:
      file: results/paper/data_labels.csv
      command: snakemake --cores 2 results/paper/data_blocks.csv --config scale=paper
      where: {task: button-press-v3}
      columns:
        query_size: Queries
        prefer_second_pct: Prefer the 2nd (%)
        prefer_first_pct: Prefer the 1st (%)
        tie_pct: Ties (%)
        segments_with_success_pct: Segments with a success (%)
        pairs_with_one_success_pct: Pairs with exactly one successful segment (%)
  - id: plate-slide-data
    page: table6
    title: "Plate-slide's pairs often contain a success, and 7-8% of them are exact ties that we label 0.5 and the official code labels 0"
    text: >-
      Item 6's data check for plate-slide, from the data report (the table here is its plate-slide rows).
      The expert block succeeds in 99 of its 100 episodes and is flagged successful on 73% of its steps,
      the other-randomisation block in 53 episodes (39% of its steps). About 30% of the 25-step segments in
      the first q pairs contain a success and 40-42% of the pairs have exactly one successful segment, as
      on button-press: success is a frequent, clear signal at every query size. Plate-slide has far more
      ties than the other Table 6 tasks, 7.0-7.8% of the pairs against 0-0.3%: its reward is capped at 10 while the
      puck is in the goal, so two segments that both spend their 25 steps there return exactly 250 (of the
      281 ties among the first 4,000 pairs, all but one are such pairs, their first segments 188 from the expert block and 93
      from the other-randomisation block; counted from the dataset with the report's loader). We label a
      tie 0.5, a soft target that says "equal"; the official code's labeller is strict and labels it 0,
      "segment 1 preferred" (docs/metaworld-data.md), and the paper's formula, a strict comparison of the
      two returns, also gives a tie a hard label. Without ties the remaining labels are balanced (46% /
      47%). Either way the pair says nothing true about which in-goal segment is better; a hard label makes
      the learner raise one segment's reward over the other's on 7% of the pairs, all of them pairs of
      expert-like segments, which could shift what the reward or critic learns near the goal. Whether that
      moves plate-slide's success rates is untested here (it would need a dataset with strict labels); we
      keep 0.5 and report the cells as measured.
    evidence:
      file: results/paper/data_labels.csv
      command: snakemake --cores 2 results/paper/data_blocks.csv --config scale=paper
      where: {task: plate-slide-v3}
      columns:
        query_size: Queries
        prefer_second_pct: Prefer the 2nd (%)
        prefer_first_pct: Prefer the 1st (%)
        tie_pct: Ties (%)
        segments_with_success_pct: Segments with a success (%)
        pairs_with_one_success_pct: Pairs with exactly one successful segment (%)
  - id: assembly-data
    page: table2
    title: "Assembly: the scripted expert itself seldom succeeds in MetaWorld v3"
    text: >-
      From the data report (the table is its assembly rows): the expert block of the regenerated assembly
      dataset succeeds in 4% of its episodes, and under 1% of the segments in the first q pairs contain a
      success, so any method trained on it can reach little success on assembly (the paper leaves
      Assembly out of Table 6 "due to low success rate", its caption says). The recipe is the
      appendix's (Appendix C), run on MetaWorld v3 with its scripted policy and the appendix's action
      noise; the paper's data were made on v2. Expect Table 2's assembly cells near 0 from these data
      until the released v2 file (`data_source: official`) is compared.
    evidence:
      file: results/paper/data_blocks.csv
      command: snakemake --cores 2 results/paper/data_blocks.csv --config scale=paper
      where: {task: assembly-v3}
      columns:
        block: Block
        episodes: Episodes
        episode_success_pct: Episodes with a success (%)
        step_success_pct: Steps flagged successful (%)
        mean_return: Mean return
  - id: metaworld-v2-v3
    page: table6
    title: "MetaWorld v3 against the paper's v2: the same tasks, different physics"
    text: >-
      Item 6's environment check, for the four Table 6 tasks. We read both versions' source: v2 in
      Farama-Foundation/Metaworld (rlworkgroup/metaworld, renamed; the official code installs its master
      branch with mujoco-py, without pinning a commit) at the commits the table names, and the metaworld 3.1.1
      that this suite installs. The tasks are unchanged: every success test, reward, start and goal range,
      episode length and scripted expert is the same, so a v3 success rate measures the same thing as the
      paper's. What changed is the physics: MuJoCo 3.3 instead of 2.1, and the constraint that drags the
      hand after its target was retuned (torque scale 1 to 5) to make up for MuJoCo 3's change to such
      constraints. The data recipe of Appendix C runs the same experts with action noise and other tasks'
      experts, so the datasets can differ from the paper's through the physics alone, most on sweep-into,
      whose expert drags the cube while gripping it, the most contact-dependent of the four. We did not run
      v2: it needs mujoco-py and MuJoCo 2.1, which this suite does not install. The paper's own released v2
      datasets (`data_source: official`, tabled to results/paper/official-data/) separate the data's part
      from the evaluation's for users who can fetch them; this machine cannot. The table is the reference
      file (a reading of the source, not a measurement), with the file and commit of every row.
    evidence:
      file: workflow/resources/metaworld_v2_v3.csv
  - id: drawer-open-ipl-lambda-paper
    page: fig6_metaworld
    title: "Drawer-open, IPL's λ at the paper's protocol: where the runs settle does not depend on λ, and every λ peaks early and falls back"
    text: >-
      The paper says IPL is "relatively consistent across different values of λ". On drawer-open with 500
      queries (IPL-IQL 3x256, 200k steps, 20 evaluation episodes every 2,500 steps; the table below is the
      measurement) that holds for all five values, λ = 0.1, 0.5, 1, 2 and 4, in a shape the paper's statistic
      does not show.
      Every seed of every λ first reaches 50% success between 5,000 and 25,000 steps, and each seed's
      best checkpoint is at 65-100% (the per-seed curves are in results/paper/curves/fig6_lambda.csv); then the
      policies fall back. Over the last quarter of training (steps 152,500 to 200,000) the five values
      settle at 34.2% (std 6.2 over seeds), 35.4% (18.5), 35.3% (6.1), 37.0% (6.2) and 31.7% (5.5),
      within 6 points of each other.
      The best checkpoint of the mean curve, the paper's statistic, is at 56-72% and
      comes at 17,500-57,500 steps; the final checkpoint alone (one evaluation of 20 episodes per seed)
      ranges from 26% to 52% across λ, a spread the last-quarter means do not have: it belongs to
      the single checkpoint (policies that still swing from one evaluation to the next), not to λ. Figure 6 is a plot without numbers in the paper's source, so these cells get no
      verdict. λ = 0.1's five seeds peak at 100% at step 37,500, 100% at step 22,500, 75% at step 22,500, 95% at step 32,500 and 95% at step 25,000;
      they spend the last quarter at 32.0%, 35.2%, 45.8%, 28.3% and 30.0%, and end at 30%, 45%, 40%, 10% and 15%.
      λ = 4's five seeds have the same shape (seed 1: 55% by step 7,500, best 70% at step 12,500, 32.5% over the last quarter, 60% final;
      seed 2: 100% at step 10,000, its first evaluation at 50% or more and its best, 31.5% over the last quarter, 40% final;
      seed 3, one thread beside an MR run: 55% by step 10,000, best 65% at step 50,000, 33.0% over the last quarter, 60% final;
      seed 4, one thread, beside λ = 4 seed 5: first succeeds at step 7,500 (35%), jumps to 75% at step 15,000 (its first evaluation at 50% or more and its best), 39.2% over the last quarter, 50% final;
      seed 5, one thread, beside λ = 4 seed 4: 65% by step 7,500, best 85% at step 15,000, 22.2% over the last quarter, 10% final). MR's reward-steps panel has the five runs of its default (20k reward steps,
      seeds 1-5: best 100% at step 15,000; 90% at step 57,500; 95% at step 85,000; 90% at step 72,500; 95% at step 10,000;
      41.8%, 42.2%, 35.5%, 47.5%, 45.0% over the last quarter; 40%, 45%, 40%, 50%, 40% final), in the same shape:
      its mean curve peaks at 68.0% (std 6.8) at step 45,000 and settles at 42.4% (std 4.0) over the last
      quarter, 7.0 points above IPL-IQL at its default λ = 0.5 (35.4%, std 18.5), 95% CI -18 to +33 (Welch,
      five seeds each): five seeds cannot tell the two apart.
      With 5,000 reward steps (a quarter of the default) MR's first three seeds (on both cores of a Zen 5):
      seed 1 first succeeds at step 10,000, already at 65%, best 100% at step 27,500, final 50%, 48.3% over the last quarter; seed 2 (resumed from its step-87,500 checkpoint) first succeeds at step 10,000 (40%), is at 50% by step 17,500, best 85% at step 115,000, final 55%, 62.5% over the last quarter; seed 3 first succeeds at step 10,000 (5%), is at 50% by step 12,500, best 75% at step 30,000, final 40%, 42.8% over the last quarter. Their last quarters are 48.3%, 62.5% and 42.8% (mean 51.2%): two above the range of the default's five seeds, 35.5–47.5% (mean 42.4%), and one inside it; three seeds are too few to set the two settings apart; the setting's other two seeds and the 10k and 50k settings are not run yet.
    evidence:
      file: results/paper/fig6_lambda.csv
      command: snakemake --cores 2 results/fig6_lambda.csv --config scale=paper finished_only=True
      require: [paper_stat_mean]
      columns:
        lam: λ
        n_seeds: Seeds
        paper_stat_mean: Best checkpoint of the mean (%)
        paper_stat_std: Std over seeds
        paper_stat_step: At step
        final_mean: At 200k (%)
        final_std: Std
        late_mean: Last quarter (%)
        late_std: Std over seeds
        late_first_step: From step
