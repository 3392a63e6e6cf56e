# Learning curves -> long-format CSVs -> the paper's tables (statistics in ipl.analysis).
# Every scale writes under its own results/<scale>/ (OUT, common.smk); results/<name> is the copy for
# the configured scale (rule current_scale), so a smoke run never touches the published quick tables.
from ipl.analysis.tables import TABLE1_EXPERIMENTS


rule curves:
    input:
        lambda wc: curves_of(wc.experiment) + rerun_request(wc.experiment),
    output:
        curves=f"{OUT}/curves/{{experiment}}.csv",
        runs=f"{OUT}/curves/{{experiment}}.runs.json",
    params:
        records=lambda wc: records_json(wc.experiment),
    log:
        f"{LOGS}/aggregate/curves_{{experiment}}.log",
    script:
        "../scripts/collect_curves.py"


rule table6:
    input:
        curves=f"{OUT}/curves/table6.csv",
        paper="workflow/resources/paper_results.csv",
    output:
        f"{OUT}/table6.csv",
    params:
        table="table6",
    log:
        f"{LOGS}/aggregate/table6.log",
    script:
        "../scripts/make_table.py"


rule table2:
    input:
        curves=f"{OUT}/curves/table2.csv",
        paper="workflow/resources/paper_results.csv",
    output:
        f"{OUT}/table2.csv",
    params:
        table="table2",
    log:
        f"{LOGS}/aggregate/table2.log",
    script:
        "../scripts/make_table.py"


rule table1:
    input:
        curves=[f"{OUT}/curves/fig3.csv", f"{OUT}/curves/fig4.csv"],
        paper="workflow/resources/paper_results.csv",
    output:
        f"{OUT}/table1.csv",
    params:
        table="table1",
    log:
        f"{LOGS}/aggregate/table1.log",
    script:
        "../scripts/make_table.py"


# Table 1 per benchmark, for a machine that holds only the D4RL or only the RoboMimic files:
#   snakemake --cores 2 results/table1_d4rl.csv      (Figure 3's runs)
#   snakemake --cores 2 results/table1_robomimic.csv (Figure 4's runs)
rule table1_benchmark:
    input:
        curves=lambda wc: f"{OUT}/curves/{TABLE1_EXPERIMENTS[wc.benchmark]}.csv",
        paper="workflow/resources/paper_results.csv",
    output:
        f"{OUT}/table1_{{benchmark}}.csv",
    wildcard_constraints:
        benchmark="d4rl|robomimic",
    params:
        table=lambda wc: f"table1_{wc.benchmark}",
    log:
        f"{LOGS}/aggregate/table1_{{benchmark}}.log",
    script:
        "../scripts/make_table.py"


rule controls_table:
    input:
        curves=f"{OUT}/curves/controls.csv",
    output:
        f"{OUT}/controls.csv",
    params:
        table="controls",
    log:
        f"{LOGS}/aggregate/controls.log",
    script:
        "../scripts/make_table.py"


# fp32 against bf16 (issue: the paper's protocol on 2 cores); not a paper artifact. Its training jobs:
#   snakemake --cores 2 results/quick/precision_check.csv --config scale=quick group_size=3
rule precision_table:
    input:
        curves=f"{OUT}/curves/precision_check.csv",
    output:
        f"{OUT}/precision_check.csv",
    params:
        table="precision_check",
    log:
        f"{LOGS}/aggregate/precision_check.log",
    script:
        "../scripts/make_table.py"


rule ablation_table:
    input:
        curves=f"{OUT}/curves/fig6_{{param}}.csv",
    output:
        f"{OUT}/fig6_{{param}}.csv",
    wildcard_constraints:
        param="lambda|reward_steps|d4rl_lambda|d4rl_reward_steps",
    params:
        table=lambda wc: "ablation_" + wc.param,
    log:
        f"{LOGS}/aggregate/fig6_{{param}}.log",
    script:
        "../scripts/make_table.py"


rule hyperparameter_tables:
    input:
        table4=["ipl/configs/d4rl.yaml", "ipl/configs/robomimic.yaml"],
        table5="ipl/configs/metaworld.yaml",
    output:
        table4="results/table4.csv",
        table5="results/table5.csv",
    log:
        "results/logs/aggregate/hyperparameters.log",
    script:
        "../scripts/hyperparameter_tables.py"
