# External files of the D4RL / RoboMimic benchmark track, keyed by their path under the resources
# folder (config: benchmark.resources, default `resources/`). `python -m ipl fetch` (ipl/data/fetch.py)
# downloads each from `url` and checks it against `sha256`. `sha256: null` means the project holds
# no digest for that file: its source publishes none and we could not fetch it to compute one.
# Such a file is accepted only against a digest the user records in <resources>/SHA256SUMS.local,
# or with --allow-unpinned (which records the digest it downloads there: trust on first use).
#
# The Preference Transformer digests are copies of ipl/data/checksums/preference_transformer.sha256
# (the file preference_transformer.py reads); load_registry() refuses to run if the two disagree.
# Generated once by a script from that file, so no digest here was typed by hand.


# --- Preference Transformer label files (Kim et al., ICLR 2023), as released with IPL (40) ---

preference_transformer/hopper-medium-replay-v2/num500_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-replay-v2/num500_human_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/hopper-medium-replay-v2/num500_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-replay-v2/num500_human_eval.npz
  sha256: 508b2e31e98be59e1222fb18045fe8662ff740de87eb862bb11806655c38a069
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/hopper-medium-replay-v2/num500_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-replay-v2/num500_script_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/hopper-medium-replay-v2/num500_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-replay-v2/num500_script_eval.npz
  sha256: 64d701b577837283d482a4a97bec9710fb0c392a969bec813810e12e3028eddf
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/hopper-medium-expert-v2/num100_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-expert-v2/num100_human_train.npz
  sha256: bc1a5e4d9390f573fd90b4f69a9b03b43976ac13e44cbda7a78fb281680ece65
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/hopper-medium-expert-v2/num100_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-expert-v2/num100_human_eval.npz
  sha256: b0214548fe111fa37b87431316076d745b71145972c17bc2da605fe74cfa649e
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/hopper-medium-expert-v2/num100_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-expert-v2/num100_script_train.npz
  sha256: 4d37423c38cf404401fe31eb95730c1362163ebc788e5a08b554826acf267cef
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/hopper-medium-expert-v2/num100_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/hopper-medium-expert-v2/num100_script_eval.npz
  sha256: e86a7001bf7447201b115990d22bf637d969de90de450c871ff60d7d2721d298
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/walker2d-medium-replay-v2/num500_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-replay-v2/num500_human_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/walker2d-medium-replay-v2/num500_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-replay-v2/num500_human_eval.npz
  sha256: 25a88e819d8a6539d960af07e9b1c26d53b9d422434dc61086e142f3a8281119
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/walker2d-medium-replay-v2/num500_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-replay-v2/num500_script_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/walker2d-medium-replay-v2/num500_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-replay-v2/num500_script_eval.npz
  sha256: 62286b7b17f9363c34d6dff74d025ae77491f4435be069708e2c701bcc8c603b
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/walker2d-medium-expert-v2/num100_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-expert-v2/num100_human_train.npz
  sha256: 61d7ebafc444a59e4f9585e3e582b0ea443912961567a87676b3be41a2900154
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/walker2d-medium-expert-v2/num100_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-expert-v2/num100_human_eval.npz
  sha256: 65ad3013a776064c950e6d3dae32c9ce9fd45c00a95fd3b8310dba8ef81e98cb
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/walker2d-medium-expert-v2/num100_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-expert-v2/num100_script_train.npz
  sha256: cd395d7a1c1fa95dda0c20e768d118fc09bea1f9731ad36455c05247bfbb6818
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/walker2d-medium-expert-v2/num100_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/walker2d-medium-expert-v2/num100_script_eval.npz
  sha256: bfe7598d4e6637ed83de1d0e0a63dad4a150511513580683541710670308abd7
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Lift/num100_q50_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num100_q50_human_train.npz
  sha256: c2057f9294fcbdf00c56cfe82f66cf3eb3bda91bef695f3da8d03fbf6e2d7565
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Lift/num100_q50_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num100_q50_human_eval.npz
  sha256: 92dbc5d8a2601101efdcf81ef97afe8ad95ce2d0119f918ab5da8ef607ac893a
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Lift/num100_q50_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num100_q50_script_train.npz
  sha256: a0d667965d4cf4aad188052c17d360600d2b347923bc2c2b60e2b1f34909e8ab
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Lift/num100_q50_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num100_q50_script_eval.npz
  sha256: 041bcea6f41625013d5ed2bc82c3e1bdac73f045410c6cf0214a539cfb26e8ed
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Lift/num500_q100_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num500_q100_human_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/Lift/num500_q100_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num500_q100_human_eval.npz
  sha256: e7fb176a860a917c87d688d2d144a2d57417eff1df349755fe8726348837271a
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Lift/num500_q100_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num500_q100_script_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/Lift/num500_q100_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Lift/num500_q100_script_eval.npz
  sha256: 25703fa4b199be94ad7e8fbecc5d1a56e2e93a9da8cd7b3612ccb02958d74dbd
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Can/num100_q50_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num100_q50_human_train.npz
  sha256: 86fd6bf89f2698385032f010981da8839c356a7f69b26398d89abf212fd40bdb
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Can/num100_q50_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num100_q50_human_eval.npz
  sha256: 920751645783945d9bd3304c21f1641a2834a1661e3dd6447dcfc608a5c26e7a
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Can/num100_q50_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num100_q50_script_train.npz
  sha256: 688319757795623c5d2534b653ebb921fdccad028ac11674dae391b4d8e16cf7
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Can/num100_q50_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num100_q50_script_eval.npz
  sha256: fbcf8cebd89098efa0af2c8f0794530263083ac6922ddab083abd29dcdca9317
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Can/num500_q100_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num500_q100_human_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/Can/num500_q100_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num500_q100_human_eval.npz
  sha256: 5bd0628e6af1e15fa415e4ea490b8183ebb6bcddf507ef0e2647fbfc2bcb047b
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Can/num500_q100_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num500_q100_script_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/Can/num500_q100_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Can/num500_q100_script_eval.npz
  sha256: b10b9c66545601172ad15b678c92c367b7d655a394925b95929b8cc1f103d8e3
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Square/num100_q50_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num100_q50_human_train.npz
  sha256: b2860a9f759d74720c17917a9a321f5a9c22e7ea1b0c10da0bc1e6e27ab2b7b2
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Square/num100_q50_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num100_q50_human_eval.npz
  sha256: 3b41da243366271f96a1b1399e9a722d2a88f1c97d691d0d8b59fde9ebe03399
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Square/num100_q50_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num100_q50_script_train.npz
  sha256: fc1c6893aad39a7178c72a9361754a362ea2132ef379e34b8d5dc9210feaa111
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Square/num100_q50_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num100_q50_script_eval.npz
  sha256: b2f17c5641fe9e38cda77c4e765523f8b789987a975bfc4d8b627b2804b2192e
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Square/num500_q100_human_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num500_q100_human_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/Square/num500_q100_human_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num500_q100_human_eval.npz
  sha256: a64e1ad0b746feef8404ae84f92dcfb5449b32eca84842350e90ec7bd947b4f4
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)

preference_transformer/Square/num500_q100_script_train.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num500_q100_script_train.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "over 4 MiB; the project has no copy, so no digest is known"

preference_transformer/Square/num500_q100_script_eval.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/preference_transformer/Square/num500_q100_script_eval.npz
  sha256: 88fb1c2c9054d1e0061c2cfb28981d788c54d718f6ae365a96dae421c2880709
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/preference_transformer/ (release commit 8037b84); labels by Kim et al. (Preference Transformer)"
  licence: MIT (inverse-preference-learning LICENSE)


# --- D4RL v2 MuJoCo datasets (Fu et al. 2020) (4). The server names files <env>_<dataset>-v2.hdf5 with
# underscores; d4rl/infos.py builds DATASET_URLS as gym_mujoco_v2/%s.hdf5 % (env + '_' + dset.replace('-', '_') + '-v2')
# (Farama-Foundation/D4RL, commit 61b0d25). D4RL publishes no checksums. ---

d4rl/hopper-medium-replay-v2.hdf5:
  url: http://rail.eecs.berkeley.edu/datasets/offline_rl/gym_mujoco_v2/hopper_medium_replay-v2.hdf5
  sha256: null
  source: "D4RL hopper-medium-replay-v2; URL from DATASET_URLS in d4rl/infos.py (Farama-Foundation/D4RL)"
  licence: CC BY 4.0 (D4RL README, Licenses)

d4rl/hopper-medium-expert-v2.hdf5:
  url: http://rail.eecs.berkeley.edu/datasets/offline_rl/gym_mujoco_v2/hopper_medium_expert-v2.hdf5
  sha256: null
  source: "D4RL hopper-medium-expert-v2; URL from DATASET_URLS in d4rl/infos.py (Farama-Foundation/D4RL)"
  licence: CC BY 4.0 (D4RL README, Licenses)

d4rl/walker2d-medium-replay-v2.hdf5:
  url: http://rail.eecs.berkeley.edu/datasets/offline_rl/gym_mujoco_v2/walker2d_medium_replay-v2.hdf5
  sha256: null
  source: "D4RL walker2d-medium-replay-v2; URL from DATASET_URLS in d4rl/infos.py (Farama-Foundation/D4RL)"
  licence: CC BY 4.0 (D4RL README, Licenses)

d4rl/walker2d-medium-expert-v2.hdf5:
  url: http://rail.eecs.berkeley.edu/datasets/offline_rl/gym_mujoco_v2/walker2d_medium_expert-v2.hdf5
  sha256: null
  source: "D4RL walker2d-medium-expert-v2; URL from DATASET_URLS in d4rl/infos.py (Farama-Foundation/D4RL)"
  licence: CC BY 4.0 (D4RL README, Licenses)


# --- RoboMimic v0.1 low_dim datasets (Mandlekar et al. 2021) (4). URLs from register_all_links() in
# robomimic/__init__.py of robomimic 0.1.0 (ARISE-Initiative/robomimic, commit 20f5d5f): rt_benchmark/<task>/<ph|mh>/low_dim.hdf5.
# robomimic publishes no checksums. ---

robomimic/lift/ph/low_dim.hdf5:
  url: http://downloads.cs.stanford.edu/downloads/rt_benchmark/lift/ph/low_dim.hdf5
  sha256: null
  source: "RoboMimic v0.1 lift ph low_dim; URL from DATASET_REGISTRY in robomimic/__init__.py (robomimic 0.1.0)"
  licence: null
  notes: "licence not stated in the registry; see the robomimic project"

robomimic/lift/mh/low_dim.hdf5:
  url: http://downloads.cs.stanford.edu/downloads/rt_benchmark/lift/mh/low_dim.hdf5
  sha256: null
  source: "RoboMimic v0.1 lift mh low_dim; URL from DATASET_REGISTRY in robomimic/__init__.py (robomimic 0.1.0)"
  licence: null
  notes: "licence not stated in the registry; see the robomimic project"

robomimic/can/ph/low_dim.hdf5:
  url: http://downloads.cs.stanford.edu/downloads/rt_benchmark/can/ph/low_dim.hdf5
  sha256: null
  source: "RoboMimic v0.1 can ph low_dim; URL from DATASET_REGISTRY in robomimic/__init__.py (robomimic 0.1.0)"
  licence: null
  notes: "licence not stated in the registry; see the robomimic project"

robomimic/can/mh/low_dim.hdf5:
  url: http://downloads.cs.stanford.edu/downloads/rt_benchmark/can/mh/low_dim.hdf5
  sha256: null
  source: "RoboMimic v0.1 can mh low_dim; URL from DATASET_REGISTRY in robomimic/__init__.py (robomimic 0.1.0)"
  licence: null
  notes: "licence not stated in the registry; see the robomimic project"

# --- The IPL authors' MetaWorld preference files (6), used with data_source: official. Each holds 10,000
# labelled pairs of 25-step segments made on MetaWorld v2 (../shared/reference/official-code.md, §4.2). The
# project has no copy, so no digest is known: the first copy a user accepts is pinned in SHA256SUMS.local. ---

metaworld_official/assembly-v2_10000.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/metaworld/assembly-v2_10000.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/metaworld/ (release commit 8037b84); labels from the MetaWorld v2 ground-truth reward"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "the project has no copy, so no digest is known"

metaworld_official/button-press-v2_10000.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/metaworld/button-press-v2_10000.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/metaworld/ (release commit 8037b84); labels from the MetaWorld v2 ground-truth reward"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "the project has no copy, so no digest is known"

metaworld_official/door-close-v2_10000.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/metaworld/door-close-v2_10000.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/metaworld/ (release commit 8037b84); labels from the MetaWorld v2 ground-truth reward"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "the project has no copy, so no digest is known"

metaworld_official/drawer-open-v2_10000.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/metaworld/drawer-open-v2_10000.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/metaworld/ (release commit 8037b84); labels from the MetaWorld v2 ground-truth reward"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "the project has no copy, so no digest is known"

metaworld_official/plate-slide-v2_10000.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/metaworld/plate-slide-v2_10000.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/metaworld/ (release commit 8037b84); labels from the MetaWorld v2 ground-truth reward"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "the project has no copy, so no digest is known"

metaworld_official/sweep-into-v2_10000.npz:
  url: https://raw.githubusercontent.com/jhejna/inverse-preference-learning/main/datasets/metaworld/sweep-into-v2_10000.npz
  sha256: null
  source: "IPL release, github.com/jhejna/inverse-preference-learning, datasets/metaworld/ (release commit 8037b84); labels from the MetaWorld v2 ground-truth reward"
  licence: MIT (inverse-preference-learning LICENSE)
  notes: "the project has no copy, so no digest is known"
