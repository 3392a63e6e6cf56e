# Figures from the long-format curves (seaborn, mean ± 1 std over seeds).
# Figures 3, 4 and the full Figure 6 need the D4RL / RoboMimic files (config `benchmark:`), which the
# DAG fetches into the resources folder first; Figure 6's MetaWorld panels alone need none of them.


rule fig3:
    input:
        f"{OUT}/curves/fig3.csv",
    output:
        png=f"{OUT}/fig3.png",
        pdf=f"{OUT}/fig3.pdf",
    log:
        f"results/logs/{SCALE}/figures/fig3.log",
    script:
        "../scripts/make_figure.py"


rule fig4:
    input:
        f"{OUT}/curves/fig4.csv",
    output:
        png=f"{OUT}/fig4.png",
        pdf=f"{OUT}/fig4.pdf",
    log:
        f"results/logs/{SCALE}/figures/fig4.log",
    script:
        "../scripts/make_figure.py"


rule fig5:
    input:
        f"{OUT}/curves/table2.csv",
    output:
        png=f"{OUT}/fig5.png",
        pdf=f"{OUT}/fig5.pdf",
    log:
        f"results/logs/{SCALE}/figures/fig5.log",
    script:
        "../scripts/make_figure.py"


rule fig6:
    input:
        f"{OUT}/curves/fig6_lambda.csv",
        f"{OUT}/curves/fig6_reward_steps.csv",
        f"{OUT}/curves/fig6_d4rl_lambda.csv",
        f"{OUT}/curves/fig6_d4rl_reward_steps.csv",
    output:
        png=f"{OUT}/fig6.png",
        pdf=f"{OUT}/fig6.pdf",
    log:
        f"results/logs/{SCALE}/figures/fig6.log",
    script:
        "../scripts/make_figure.py"


rule fig6_metaworld:
    input:
        f"{OUT}/curves/fig6_lambda.csv",
        f"{OUT}/curves/fig6_reward_steps.csv",
    output:
        png=f"{OUT}/fig6_metaworld.png",
        pdf=f"{OUT}/fig6_metaworld.pdf",
    log:
        f"results/logs/{SCALE}/figures/fig6_metaworld.log",
    script:
        "../scripts/make_figure.py"
