# Tooth faults with the severity grids of the open datasets (README: Faults besides the pitch crack).
# Laid over config/config.yaml: snakemake --cores 2 --configfile config/faults-full.yaml
# UoC (Cao, Zhang and Tang 2018) has five chipping severities; MCC5-THU has three severities of each
# fault. Neither gives its severities in this pair's units, so the grids are spread evenly over each
# fault's allowed range on this pair (assumption): a chip down to 2.4 of the 2.61 mm the flank allows,
# a spall up to 2.0 of the 2.17 mm from its start to the tip, a root crack up to 1.4 of the 1.58 mm
# before its tip passes the centreline.
faults:
  tip_chip:
    depth_mm: [0.4, 0.9, 1.4, 1.9, 2.4]   # UoC-like: five chipping severities
    width_fraction: 0.5
  spall:
    length_mm: [0.5, 1.25, 2.0]           # MCC5-like: three severities
    start_radius_mm: 26.5
    width_fraction: 0.5
  root_crack:
    depth_mm: [0.35, 0.7, 1.4]            # MCC5-like: three severities
    angle_deg: 70.0
    width_fraction: 1.0
  missing_tooth: {}
