# The crack model as a stated uncertainty (README: the crack model): the default's variants and the
# idealised and the realistic gears under the finite-element crack, with frictionless and with stuck crack faces. The
# benchmark's summary then gives a90 under each crack model and the band between them.
# Laid over config/config.yaml: snakemake --cores 2 --configfile config/crack-models.yaml
variants: [idealised, realistic, idealised_fem_mu0, idealised_fem_stuck, realistic_fem_mu0, realistic_fem_stuck]
# The study is of the pitch crack's model. The tooth faults' stiffness does not depend on it, and no seed depends
# on the variant, so their runs in the four finite-element variants would repeat the two default variants' bit for
# bit (28 simulate jobs of 15 to 25 s each on 2 cores): none here.
faults: null
