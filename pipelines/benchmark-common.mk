# Rules shared by pipelines/benchmark2d.mk and pipelines/benchmark3d.mk (docs/pipelines.md).
# The including file sets the scene variables (SCENE, DIM, SIZE_ARG, APERTURE, ..., COARSE_CELLS,
# LEVELS, H_FLUID, FD_NO_SLIP, BF_NO_SLIP, FLUX_PLANES, CONV_RUNS); everything below is generic.
#
# Steps (one file per step, each written by one tool, so `make -j2` runs independent steps
# side by side and an interrupted run resumes where it stopped):
#   solid.h5 + channels.h5   surf2solid --scene $(SCENE) --fluid-mesh   (solid; body-fitted channels)
#   coarse.h5                box-mesh, the fluid box
#   fluid.h5                 refine-by-indicator coarse.h5 solid.h5     (refined where the solid is not)
#   transfer.h5              assemble-transfer solid.h5 fluid.h5        (T_fsi, indicator T.1;
#                            not made with COUPLING=cut)
#   fd.h5                    solve-fluid fluid.h5 --solid ... (FD run: rigid solid at rest)
#   bf.h5                    solve-fluid channels.h5 (body-fitted run)
#   fd_on_channels.h5        assemble-transfer fd.h5 channels.h5 --field velocity --multiplier l2
#   summary.json             scripts/compare_benchmark.py
#   figures.stamp            scripts/plot_benchmark.py (velocity_fd_vs_bf.png, profiles.png)
# and, when CONV_RUNS is not empty, conv/<NX>x<NY>[x<NZ>]_L<levels>/fd.h5: the FD run on other
# coarse meshes / levels for the convergence table in summary.json.

.DELETE_ON_ERROR:
.SUFFIXES:

BIN    ?= build/bin
PYTHON ?= /usr/bin/python3
# MPI launcher of the FD solves and transfers, e.g. MPIRUN="mpirun -n 2" with LINEAR_SOLVER=petsc
# (docs/scale.md; as root also OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1).
MPIRUN ?=
SRC    := $(patsubst %/,%,$(dir $(lastword $(filter %benchmark-common.mk,$(MAKEFILE_LIST)))))/..

# Materials (the paper: water, nu = 1e-6 m^2/s).
DENSITY   ?= 1000
VISCOSITY ?= 1e-3
# Pressure drop: P_IN on the left / the branch mouths, P_OUT on the right / the outlet (Pa).
P_IN  ?= 1
P_OUT ?= 0
# Selective refinement of the fluid box (docs/refinement.md).
REFINE_THRESHOLD ?= 0.99
# INDICATOR=cut refines by the exact cut (cells with wall, fluid near them, never rock), the default
# with COUPLING=cut (26 % fewer fluid nodes in 3D at the same error, docs/refinement.md);
# WALL_LAYERS limits the fluid cells refined to that many layers from the wall.
INDICATOR        ?= $(if $(filter cut,$(COUPLING)),cut,coverage)
WALL_LAYERS      ?= all
REFINE_OPTS = $(if $(filter cut,$(INDICATOR)),--indicator cut --wall-layers $(WALL_LAYERS),--refine-threshold $(REFINE_THRESHOLD) --indicator $(INDICATOR))
# Fictitious-domain coupling (docs/fluid.md): multiplier = exact v = 0 on the indicated nodes;
# cut = the fluid on the exact fluid part of the cut cells, Nitsche walls, ghost penalty (no
# transfer.h5: solve-fluid cuts the cells itself; the volume-coupling variables below are unused).
COUPLING            ?= multiplier
# COUPLING=cut: solve-fluid's --nitsche-penalty and --ghost-penalty GU[,GP]; empty = its defaults.
NITSCHE_PENALTY     ?=
GHOST_PENALTY       ?=
# reaction: tau_M inside the solid with the penalty's reaction, no PSPG mass flux through the solid
SOLID_STABILIZATION ?= reaction
PENALTY             ?= 1e-4
# INDICATOR_THRESHOLD: the old name of COUPLING_THRESHOLD, kept for one release
COUPLING_THRESHOLD  ?= $(if $(INDICATOR_THRESHOLD),$(INDICATOR_THRESHOLD),0.1)
LINEAR_SOLVER       ?= auto
QUIET               ?= --quiet

SCENE_OPTS = --scene $(SCENE) --size $(SIZE_ARG) --aperture $(APERTURE) --intersection-x $(XI) \
             --branch-angles $(ANGLES) --h-fracture $(H_FRACTURE) --h-far $(H_FAR) --h-fluid $(H_FLUID)
FLUID_EXTRA ?=
FLUID_OPTS = --density $(DENSITY) --viscosity $(VISCOSITY) --linear-solver $(LINEAR_SOLVER) \
             $(foreach p,$(FLUX_PLANES),--flux-plane $(p)) $(FLUID_EXTRA)
ifeq ($(COUPLING),cut)
FD_COUPLING_OPTS = --coupling cut $(if $(NITSCHE_PENALTY),--nitsche-penalty $(NITSCHE_PENALTY)) \
                   $(if $(GHOST_PENALTY),--ghost-penalty $(GHOST_PENALTY))
FD_TRANSFER      =
FD_TRANSFER_OPT  =
conv_transfer    =
NOTES_COUPLING   = nitsche_penalty=$(or $(NITSCHE_PENALTY),default) ghost_penalty=$(or $(GHOST_PENALTY),default)
else
FD_COUPLING_OPTS = --coupling $(COUPLING) --solid-stabilization $(SOLID_STABILIZATION) --relative-penalty $(PENALTY) \
                   --coupling-threshold $(COUPLING_THRESHOLD)
FD_TRANSFER      = $(OUT)/transfer.h5
FD_TRANSFER_OPT  = --transfer $(OUT)/transfer.h5
conv_transfer    = $(OUT)/conv/$(1)/transfer.h5
NOTES_COUPLING   = solid_stabilization=$(SOLID_STABILIZATION) penalty=$(PENALTY) coupling_threshold=$(COUPLING_THRESHOLD)
endif
FD_OPTS    = $(FD_COUPLING_OPTS) --pressure left=$(P_IN) --pressure right=$(P_OUT) --no-slip $(FD_NO_SLIP)
BF_OPTS    = --pressure inlet=$(P_IN) --pressure outlet=$(P_OUT) --no-slip $(BF_NO_SLIP)

CONV_FILES = $(foreach r,$(CONV_RUNS),$(OUT)/conv/$(r)/fd.h5)
FIGURES    = $(OUT)/velocity_fd_vs_bf.png $(OUT)/profiles.png

# MODEL=reynolds (docs/reynolds.md, "benchmark2d", "benchmark3d"): instead of the FD run, the
# Reynolds (local cubic law) network of the scene's three channels (solve-reynolds --scene, no mesh)
# against the body-fitted run and its 2h companion: reynolds.h5, reynolds_vs_bf.json.
MODEL ?= fd
ifeq ($(MODEL),reynolds)
BF_EXTRAPOLATE = yes
endif

.PHONY: all summary figures convergence reynolds clean
ifeq ($(MODEL),reynolds)
all: $(OUT)/reynolds_vs_bf.json
else
all: $(OUT)/summary.json $(OUT)/figures.stamp
endif
reynolds: $(OUT)/reynolds_vs_bf.json
summary: $(OUT)/summary.json
figures: $(OUT)/figures.stamp
convergence: $(CONV_FILES)

$(OUT)/.dir:
	mkdir -p $(OUT) && touch $@

# One surf2solid run writes both meshes (grouped target: made once under -j).
$(OUT)/solid.h5 $(OUT)/channels.h5 &: | $(OUT)/.dir
	$(BIN)/surf2solid $(SCENE_OPTS) $(QUIET) -o $(OUT)/solid.h5 --fluid-mesh $(OUT)/channels.h5

$(OUT)/coarse.h5: | $(OUT)/.dir
	$(BIN)/box-mesh --size $(SIZE_ARG) --cells $(COARSE_CELLS) $(QUIET) -o $@

$(OUT)/fluid.h5: $(OUT)/coarse.h5 $(OUT)/solid.h5
	$(BIN)/refine-by-indicator $^ --levels $(LEVELS) $(REFINE_OPTS) $(QUIET) -o $@

$(OUT)/transfer.h5: $(OUT)/solid.h5 $(OUT)/fluid.h5
	$(MPIRUN) $(BIN)/assemble-transfer $^ --field ones $(QUIET) -o $@

# FD run: the rigid solid at rest (zero velocity on the overlap), pressure drop left -> right,
# no-slip on the lateral box sides.
$(OUT)/fd.h5: $(OUT)/fluid.h5 $(OUT)/solid.h5 $(FD_TRANSFER)
	$(MPIRUN) $(BIN)/solve-fluid $(OUT)/fluid.h5 --solid $(OUT)/solid.h5 $(FD_TRANSFER_OPT) \
	  $(FD_OPTS) $(FLUID_OPTS) $(QUIET) -o $@

# Body-fitted run on the channels alone, same pressures, no-slip walls.
$(OUT)/bf.h5: $(OUT)/channels.h5
	$(BIN)/solve-fluid $< $(BF_OPTS) $(FLUID_OPTS) $(QUIET) -o $@

# BF_EXTRAPOLATE=yes: a second body-fitted run at 2 H_FLUID, for the Richardson extrapolation of
# the body-fitted flow rates (the 3D P1 channel mesh converges slowly: docs/pipelines.md).
ifeq ($(BF_EXTRAPOLATE),yes)
BF_COARSE = $(OUT)/bf_coarse.h5
H_FLUID_COARSE = $(shell awk 'BEGIN{printf "%.10g", 2*$(H_FLUID)}')
$(OUT)/channels_coarse.h5: | $(OUT)/.dir
	$(BIN)/surf2solid $(subst --h-fluid $(H_FLUID),--h-fluid $(H_FLUID_COARSE),$(SCENE_OPTS)) $(QUIET) \
	  -o $(OUT)/solid_for_coarse_channels.h5 --fluid-mesh $@
$(OUT)/bf_coarse.h5: $(OUT)/channels_coarse.h5
	$(BIN)/solve-fluid $< $(BF_OPTS) $(FLUID_OPTS) $(QUIET) -o $@
endif

# The Reynolds network of the channels (constant aperture: the validity decision applies); front and
# back are no flow (the Reynolds equation has no side walls; reynolds_vs_bf.json's duct factor in 3D).
$(OUT)/reynolds.h5: | $(OUT)/.dir
	$(BIN)/solve-reynolds --scene $(SCENE) --size $(SIZE_ARG) --aperture $(APERTURE) --intersection-x $(XI) \
	  --branch-angles $(ANGLES) --viscosity $(VISCOSITY) --density $(DENSITY) \
	  --pressure inlet=$(P_IN) --pressure outlet=$(P_OUT) --no-slip front,back $(QUIET) -o $@
$(OUT)/reynolds_vs_bf.json: $(SRC)/scripts/compare_reynolds_benchmark.py $(SRC)/scripts/compare_benchmark.py \
                            $(OUT)/reynolds.h5 $(OUT)/bf.h5 $(BF_COARSE)
	$(PYTHON) $(SRC)/scripts/compare_reynolds_benchmark.py --scene $(SCENE) --dir $(OUT) -o $@

# L2 projection of the FD velocity onto the body-fitted mesh (D = its mass matrix).
$(OUT)/fd_on_channels.h5: $(OUT)/fd.h5 $(OUT)/channels.h5
	$(MPIRUN) $(BIN)/assemble-transfer $^ --multiplier l2 --field velocity $(QUIET) -o $@

# Convergence runs: conv/<cells>_L<levels>/ with <cells> = NXxNY[xNZ].
conv_cells  = $(subst x,$(comma),$(firstword $(subst _L, ,$(1))))
conv_levels = $(lastword $(subst _L, ,$(1)))
comma := ,
$(OUT)/conv/%/coarse.h5: | $(OUT)/.dir
	mkdir -p $(@D)
	$(BIN)/box-mesh --size $(SIZE_ARG) --cells $(call conv_cells,$*) $(QUIET) -o $@
$(OUT)/conv/%/fluid.h5: $(OUT)/conv/%/coarse.h5 $(OUT)/solid.h5
	$(BIN)/refine-by-indicator $^ --levels $(call conv_levels,$*) $(REFINE_OPTS) $(QUIET) -o $@
$(OUT)/conv/%/transfer.h5: $(OUT)/solid.h5 $(OUT)/conv/%/fluid.h5
	$(MPIRUN) $(BIN)/assemble-transfer $^ $(QUIET) -o $@
$(OUT)/conv/%/fd.h5: $(OUT)/conv/%/fluid.h5 $(OUT)/solid.h5 $(call conv_transfer,%)
	$(MPIRUN) $(BIN)/solve-fluid $< --solid $(OUT)/solid.h5 $(if $(FD_TRANSFER),--transfer $(OUT)/conv/$*/transfer.h5) \
	  $(FD_OPTS) $(FLUID_OPTS) $(QUIET) -o $@
.PRECIOUS: $(OUT)/conv/%/coarse.h5 $(OUT)/conv/%/fluid.h5 $(OUT)/conv/%/transfer.h5 $(OUT)/conv/%/fd.h5

$(OUT)/summary.json: $(SRC)/scripts/compare_benchmark.py $(OUT)/solid.h5 $(OUT)/channels.h5 $(OUT)/fluid.h5 \
                     $(FD_TRANSFER) $(OUT)/fd.h5 $(OUT)/bf.h5 $(OUT)/fd_on_channels.h5 $(BF_COARSE) $(CONV_FILES)
	$(PYTHON) $(SRC)/scripts/compare_benchmark.py --scene $(SCENE) --dir $(OUT) --size $(SIZE) \
	  --notes "coupling=$(COUPLING) $(NOTES_COUPLING) refine_threshold=$(REFINE_THRESHOLD) coarse=$(COARSE_CELLS) levels=$(LEVELS) h_fluid=$(H_FLUID) rho=$(DENSITY) mu=$(VISCOSITY) p_in=$(P_IN) p_out=$(P_OUT)" \
	  $(foreach f,$(CONV_FILES),--conv $(f)) -o $@

$(OUT)/figures.stamp: $(SRC)/scripts/plot_benchmark.py $(OUT)/summary.json
	MPLBACKEND=Agg $(PYTHON) $(SRC)/scripts/plot_benchmark.py --dir $(OUT)
	touch $@

clean:
	rm -rf $(OUT)
