# When does fusing the expert's rules with rules from data beat simply averaging
# them? Every fusion operator below (wavg at three alphas), the expert's rules
# alone and the data's rules alone start fuzzy RL on the payload walk; each start
# is walked on the four held-out scenarios before and after learning, 5 seeds.
# 60 points of 33 walks each: about 10 minutes on 2 free cores.
#   lnhd sweep sweeps/fusion.yaml --out runs/sweep
#   lnhd sweep sweeps/fusion.yaml --quick --out runs/sweep-quick   # seconds
lnhd: 1
sweep:
  op: [mean, wavg, min, max, prod, probsum, geometric, lukasiewicz]
  alpha: [0.25, 0.5, 0.75]      # wavg only: the expert's weight
  sources: [expert, data, both]
  seed: [0, 1, 2, 3, 4]
  feedback: [fuzzy]
trials: 25
train: ../robots/scenarios/payload.yaml
evaluate:
  - ../robots/scenarios/heldout_stride.yaml
  - ../robots/scenarios/heldout_load.yaml
  - ../robots/scenarios/heldout_shove.yaml
  - ../robots/scenarios/heldout_downhill.yaml
quick:
  sweep: {op: [mean], sources: [expert, both], seed: [0]}
  trials: 0
