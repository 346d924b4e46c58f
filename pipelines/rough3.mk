# The paper's rough intersection scene (Sec. "Intersecting Fracture with rough surface topology"):
# three bodies with synthetic rough faces, the top and bottom displaced toward each other in STEPS
# load steps, fluid driven by a pressure drop from left to right, one fsi-step per load step.
#
#   make -f pipelines/rough3.mk                      # CI size (cut cells; about a minute on 2 cores)
#   make -f pipelines/rough3.mk SIZE=study -j2       # the CI cut at twice the resolution, 4 load steps
#   make -f pipelines/rough3.mk SIZE=paper           # the paper's sizes at 30 Pa, cut cells (> 24 GiB: docs/fsi.md)
#   make -f pipelines/rough3.mk OUT=/tmp/r STEPS=5 CLOSURE=4e-4 DP=1
#   make -f pipelines/rough3.mk convergence -j2      # the fluid at 3 resolutions (CONV_GRIDS), Richardson
#                                                    # and GCI per load step: convergence.json, .png
#   make -f pipelines/rough3.mk convergence CONV_COUPLINGS="cut penalty"   # one curve per coupling
#   make -f pipelines/rough3.mk MODEL=reynolds       # the closure curve by the Reynolds (local cubic law)
#                                                    # network of the three fractures (docs/reynolds.md)
#
# Each step's state depends on the previous one (pattern rule, secondary expansion), so any step
# can be re-run or restarted. Outputs in $(OUT): step_NNN.h5 (+ .xdmf, _fluid.xdmf), fsi_reynolds_NNN.h5
# (Reynolds on each state's geometry, compared in summary.json), the series
# solid_series.xdmf / fluid_series.xdmf (ParaView: one time series over the load), summary.json and
# the figures (scripts/rough3_report.py). docs/fsi.md lists every variable.

# A scene file (docs/scene-file.md): make -f pipelines/rough3.mk SCENE=data/scenes/rough3-ci.toml
# takes every value of the scene (instead of the SIZE defaults below); variables on the make command
# line still override. scripts/scene_to_make.py turns the TOML into make variables.
ifdef SCENE
SCENE_MK := $(or $(TMPDIR),/tmp)/fracfsi-scene-$(shell id -u)-$(notdir $(basename $(SCENE))).mk
ifneq ($(shell /usr/bin/python3 $(dir $(lastword $(MAKEFILE_LIST)))../scripts/scene_to_make.py $(SCENE) \
         --pipeline rough3 -o $(SCENE_MK) >&2 && echo ok),ok)
$(error $(SCENE): not a valid rough3 scene file (scripts/scene_to_make.py, docs/scene-file.md))
endif
include $(SCENE_MK)
endif
.DELETE_ON_ERROR:
.SECONDEXPANSION:
.PHONY: all figures clean convergence

SIZE   ?= ci
BUILD  ?= build
BIN    ?= $(BUILD)/bin
OUT    ?= results/rough3
PYTHON ?= /usr/bin/python3

ifeq ($(SIZE),paper)
  # The paper: 100 mm x 100 mm surfaces, D = 2.5, isotropic, sigma 1 mm, LT = LM = 10 mm; domain 96 x 44 x 44 mm^3;
  # top and bottom displaced toward each other by 0 ... 0.6 mm (docs/fsi.md, "Paper size").
  SURFACE      ?= 0.1,0.1
  GRID         ?= 256,256
  SIGMA        ?= 1e-3
  TRANSITION   ?= 0.01
  MISMATCH     ?= 0.01
  APERTURE     ?= 1e-3
  BOX          ?= 0.096,0.044,0.044
  # the solid: 127 910 nodes (582 194 tets) against the paper's 126 614 (H_FRACTURE 1e-3: 27 035 nodes)
  H_FRACTURE   ?= 4.5e-4
  H_FAR        ?= 4e-3
  # the fluid: 2 mm coarse cells, 3 levels: h = 0.25 mm = a/4 at the fractures (the floor: h <= a/4 of the
  # mean initial aperture a = APERTURE; do not lower it); refined only where the cut finds fluid or wall
  # (INDICATOR=cut, docs/refinement.md), solved on the cut cells (COUPLING=cut): no unknowns in the rock
  # (the defaults of INDICATOR and COUPLING, set after the SIZE blocks)
  FLUID_CELLS  ?= 48,22,22
  LEVELS       ?= 3
  STEPS        ?= 6
  CLOSURE      ?= 6e-4
  # The paper's 1 MPa is Re ~ 2.6e6 by the cubic law (fsi-step refuses it, exit 2: docs/fsi.md); 30 Pa is
  # Re = 78 by fsi-step's estimate (w = 1.44 mm, the three fractures' open volume / (L depth)), laminar
  # (issue 21: Re <= 100); Navier-Stokes by --flow auto.
  DP           ?= 30
  FLOW         ?=
else
  ifeq ($(SIZE),study)
    # The CI cut below at twice the solid and fluid resolution (h at the fractures 0.19 mm, 3 cells
    # across the mean aperture) and four load steps: a resolution check of the CI figures on 2 cores.
    H_FRACTURE ?= 2.5e-4
    H_FAR      ?= 1e-3
    LEVELS     ?= 2
    STEPS      ?= 4
  endif
  # CI: a 12 x 6 x 6 mm^3 cut of the scene with the same statistics scaled; 0.1 Pa keeps Re ~ 0.4 (Stokes).
  SURFACE      ?= 0.012,0.006
  GRID         ?= 25,13
  SIGMA        ?= 1.5e-4
  TRANSITION   ?= 1e-3
  MISMATCH     ?= 2e-3
  APERTURE     ?= 6e-4
  BOX          ?= 0.012,0.006,0.006
  H_FRACTURE   ?= 5e-4
  H_FAR        ?= 1.5e-3
  FLUID_CELLS  ?= 16,8,8
  LEVELS       ?= 1
  STEPS        ?= 2
  CLOSURE      ?= 4e-4
  DP           ?= 0.1
  FLOW         ?= --stokes
endif
FRACTAL      ?= 2.5
ANISOTROPY   ?= 1
SEED         ?= 2019
YOUNG        ?= 1e10
POISSON      ?= 0.33
DENSITY      ?= 1000
VISCOSITY    ?= 1e-3
PENALTY      ?= 1e-8
# The cut cells (issue 19; docs/fsi.md "Cut mode"): the walls where the deformed rock cuts the cells, on
# one rank. Measured at the CI size: Reynolds / Navier-Stokes 0.43-1.16 per plane while open against
# the volume coupling's 2.9-9.6 (it closes channels below a cell), on 71 % of the fluid nodes.
# COUPLING=penalty is the paper's volume coupling (eq_coupling_weak), the default under MPIRUN.
COUPLING     ?= $(if $(strip $(MPIRUN)),penalty,cut)
THRESHOLD    ?= 0.5
SOLID_STABILIZATION ?= reaction
REFINE_THRESHOLD ?= 0.99
# INDICATOR=cut: refine by the exact cut (cells with wall and the fluid, never rock; docs/refinement.md),
# the default with the cut cells; coverage: where the solid's coverage is below REFINE_THRESHOLD.
# Every coupling of a convergence study refines by the same INDICATOR (the same meshes).
INDICATOR    ?= $(if $(filter cut,$(COUPLING)),cut,coverage)
REFINE_OPTS = $(if $(filter cut,$(INDICATOR)),--indicator cut,--refine-threshold $(REFINE_THRESHOLD))
TOLERANCE    ?= 1e-9
MAX_ITERATIONS ?= 20

# The solid: top and bottom displaced toward each other, rollers on the sides, the wedge held at its
# left end in z (the loading is symmetric); contact pairs of docs/geometry.md (rough3).
SOLID_BC = --displace left=0,free,free --displace right=0,free,free \
           --displace front=free,0,free --displace back=free,0,free --displace wedge_left=0,free,0
CONTACT  = --contact wedge_upper_fracture:top_body_fracture_branch \
           --contact bottom_body_fracture_main:top_body_fracture_main \
           --contact bottom_body_fracture_branch:wedge_lower_fracture
FLUID_BC = --pressure left=$(DP) --pressure right=0 --no-slip top,bottom,front,back
# MPIRUN="mpirun -n 2" runs every step on 2 ranks with the PETSc solvers (docs/scale.md)
MPIRUN ?=
ifneq ($(strip $(MPIRUN)),)
FLOW += --fluid-linear-solver petsc --contact-linear-solver petsc
endif
# $(call fsi_with,COUPLING): fsi-step with the scene's options and that fictitious-domain coupling
fsi_with = $(MPIRUN) $(BIN)/fsi-step --quiet $(SOLID_BC) $(CONTACT) $(FLUID_BC) $(FLOW) \
      --young $(YOUNG) --poisson $(POISSON) --density $(DENSITY) --viscosity $(VISCOSITY) \
      --coupling $(1) --relative-penalty $(PENALTY) --coupling-threshold $(THRESHOLD) \
      --solid-stabilization $(SOLID_STABILIZATION) --fluid-follows-solid \
      --tolerance $(TOLERANCE) --max-iterations $(MAX_ITERATIONS)
FSI = $(call fsi_with,$(COUPLING))

pad       = $(shell printf '%03d' $(1))
STEP_IDS := $(foreach n,$(shell seq 0 $(STEPS)),$(call pad,$(n)))
STATES   := $(foreach n,$(STEP_IDS),$(OUT)/step_$(n).h5)
prev_step = $(call pad,$(shell expr $(1) - 1))
# closure per side of step N (m)
load_of   = $(shell awk 'BEGIN { printf "%.6g", $(CLOSURE) * $(1) / $(STEPS) }')

# MODEL=reynolds (docs/reynolds.md, "rough3"): the closure curve by the Reynolds equation on the three
# fractures' aperture grids placed as the scene places them, minus the closure of a contact solve per
# load step (solve-contact, no fluid); OUT/reynolds_NNN.h5 and the curve OUT/reynolds_curve.csv.
# --flow reynolds: forced, so that the curve runs at every size and load step whatever the model
# decision says (at the CI size steps 0 and 1 pass it, rms slopes 0.18 and 0.30 below the measured
# 0.4; step 2, closed at the outlet, has 0.44; docs/reynolds.md "Validity"); recorded as forced.
# MODEL=reynolds-fsi: the same curve two-way coupled, fsi-step --flow reynolds per load step (docs/fsi.md,
# "fsi-step --flow reynolds"): the Reynolds pressure on the contact state's own deformed faces (route (b),
# no grids) pushes both faces apart; OUT/rfsi_NNN.h5 and OUT/rfsi_curve.csv.
MODEL ?= fsi
ifeq ($(MODEL),reynolds)
all: $(OUT)/reynolds_curve.csv
else ifeq ($(MODEL),reynolds-fsi)
all: $(OUT)/rfsi_curve.csv
else
all: $(OUT)/summary.json
endif
FRACTURES = $(OUT)/fracture_main.h5 $(OUT)/fracture_upper.h5 $(OUT)/fracture_lower.h5
# the pairs of the main, upper and lower fracture, in solve-reynolds' plane order
REYNOLDS_PAIRS = --contact bottom_body_fracture_main:top_body_fracture_main \
                 --contact wedge_upper_fracture:top_body_fracture_branch \
                 --contact bottom_body_fracture_branch:wedge_lower_fracture
$(OUT)/contact_%.h5: $(OUT)/solid.h5
	$(BIN)/solve-contact --quiet $< $(SOLID_BC) $(CONTACT) --young $(YOUNG) --poisson $(POISSON) \
	  --displace top=free,free,-$(call load_of,$*) --displace bottom=free,free,$(call load_of,$*) -o $@ > $(@:.h5=.log)
$(OUT)/reynolds_%.h5: $(OUT)/contact_%.h5 $(OUT)/contact_000.h5 $(FRACTURES)
	$(BIN)/solve-reynolds --scene rough3 --size $(BOX) $(FRACTURES) --viscosity $(VISCOSITY) \
	  --pressure left=$(DP) --pressure right=0 --no-slip front,back $(REYNOLDS_PAIRS) \
	  --closure $< --closure-reference $(OUT)/contact_000.h5 --flow reynolds -o $@ > $(@:.h5=.log) 2>&1
# The default (fsi) path: Reynolds on each fsi-step state's deformed geometry (the grids minus the
# state's closure from step 0), one pressure boundary per plane so the flow per plane is reported;
# summary.json compares it with the Navier-Stokes flow per plane and in total (docs/reynolds.md).
FSI_REYNOLDS := $(foreach n,$(STEP_IDS),$(OUT)/fsi_reynolds_$(n).h5)
$(OUT)/fsi_reynolds_%.h5: $(OUT)/step_%.h5 $(OUT)/step_000.h5 $(FRACTURES)
	$(BIN)/solve-reynolds --scene rough3 --size $(BOX) $(FRACTURES) --viscosity $(VISCOSITY) \
	  --pressure upper_left=$(DP) --pressure lower_left=$(DP) --pressure main_right=0 --no-slip front,back \
	  $(REYNOLDS_PAIRS) --closure $< --closure-reference $(OUT)/step_000.h5 --flow reynolds -o $@ > $(@:.h5=.log) 2>&1
$(OUT)/reynolds_curve.csv: $(foreach n,$(STEP_IDS),$(OUT)/reynolds_$(n).h5)
	$(PYTHON) -c 'import sys, h5py; print("step,closure_per_side_m,flow_m3_s,hydraulic_aperture_m,contact_fraction"); \
	  [print("%d,%.6g,%.6g,%.6g,%.6g" % (int(p[-6:-3]), $(CLOSURE) * int(p[-6:-3]) / $(STEPS), \
	   *(float(h5py.File(p)["results/" + k][0]) for k in ("flow", "hydraulic_aperture", "contact_fraction")))) \
	   for p in sys.argv[1:]]' $^ > $@

RFSI = $(BIN)/fsi-step --quiet --flow reynolds $(SOLID_BC) $(CONTACT) --pressure xmin=$(DP) --pressure xmax=0 \
       --no-slip ymin,ymax --young $(YOUNG) --poisson $(POISSON) --viscosity $(VISCOSITY) \
       --tolerance $(TOLERANCE) --max-iterations $(MAX_ITERATIONS)
$(OUT)/rfsi_000.h5: $(OUT)/solid.h5
	$(RFSI) $< --displace top=free,free,0 --displace bottom=free,free,0 --load 0 -o $@ > $(@:.h5=.log)
$(OUT)/rfsi_%.h5: $$(OUT)/rfsi_$$(call prev_step,$$*).h5
	$(RFSI) $< --load $(call load_of,$*) \
	  --displace top=free,free,-$(call load_of,$*) --displace bottom=free,free,$(call load_of,$*) -o $@ > $(@:.h5=.log)
$(OUT)/rfsi_curve.csv: $(foreach n,$(STEP_IDS),$(OUT)/rfsi_$(n).h5)
	$(PYTHON) -c 'import sys, h5py; print("step,closure_per_side_m,flow_m3_s,hydraulic_aperture_m,contact_fraction,coupling_iterations"); \
	  [print("%d,%.6g,%.6g,%.6g,%.6g,%d" % (int(p[-6:-3]), $(CLOSURE) * int(p[-6:-3]) / $(STEPS), \
	   *(float(h5py.File(p)["reynolds/results/" + k][0]) for k in ("flow", "hydraulic_aperture", "contact_fraction")), \
	   int(h5py.File(p)["results/coupling/iterations"][0]))) \
	   for p in sys.argv[1:]]' $^ > $@

# 1. Three synthetic fractures sharing their upper surface (matched at long wavelengths).
$(OUT)/fracture_%.h5: | $(OUT)
	$(BIN)/synth-fracture --quiet --size $(SURFACE) --grid $(GRID) --fractal-dimension $(FRACTAL) \
	  --anisotropy $(ANISOTROPY) --roughness-std $(SIGMA) --transition-length $(TRANSITION) \
	  --mismatch-length $(MISMATCH) --mean-aperture $(APERTURE) --seed $(SEED) \
	  --lower-seed $(if $(filter main,$*),1,$(if $(filter upper,$*),2,3)) -o $@

# 2. The closed, meshed bodies.
$(OUT)/solid.h5: $(OUT)/fracture_main.h5 $(OUT)/fracture_upper.h5 $(OUT)/fracture_lower.h5
	$(BIN)/surf2solid --quiet --scene rough3 --size $(BOX) --h-fracture $(H_FRACTURE) --h-far $(H_FAR) $^ -o $@

# 3. The fluid box, refined where the solid's indicator says fracture (eq_indicator).
$(OUT)/fluid_box.h5: | $(OUT)
	$(BIN)/box-mesh --quiet --size $(BOX) --cells $(FLUID_CELLS) -o $@
$(OUT)/fluid.h5: $(OUT)/fluid_box.h5 $(OUT)/solid.h5
	$(BIN)/refine-by-indicator --quiet $^ --levels $(LEVELS) $(REFINE_OPTS) -o $@

# 4. Load steps: step 0 is the unloaded scene, step N starts from step N-1.
$(OUT)/step_000.h5: $(OUT)/solid.h5 $(OUT)/fluid.h5
	$(FSI) $< --fluid-mesh $(OUT)/fluid.h5 --displace top=free,free,0 --displace bottom=free,free,0 --load 0 -o $@ \
	  > $(@:.h5=.log)
$(OUT)/step_%.h5: $$(OUT)/step_$$(call prev_step,$$*).h5
	$(FSI) $< --load $(call load_of,$*) \
	  --displace top=free,free,-$(call load_of,$*) --displace bottom=free,free,$(call load_of,$*) -o $@ > $(@:.h5=.log)

# 5. The series (one time series in ParaView, time = load), summary.json and figures.
$(OUT)/solid_series.xdmf: $(STATES)
	$(BIN)/xdmf-series --quiet $^ --time load -o $@
$(OUT)/fluid_series.xdmf: $(STATES)
	$(BIN)/xdmf-series --quiet $^ --time load --root /fluid -o $@
# the figures' titles: scene, SIZE, model (the flow and the coupling) and load
model_label = $(if $(filter --stokes,$(FLOW)),Stokes,Navier-Stokes), $(1) coupling
REPORT_SCRIPTS = scripts/rough3_report.py scripts/rough3_stress.py
$(OUT)/summary.json: $(STATES) $(FSI_REYNOLDS) $(OUT)/solid_series.xdmf $(OUT)/fluid_series.xdmf $(REPORT_SCRIPTS)
	$(PYTHON) scripts/rough3_report.py $(OUT) --steps $(STEPS) --size $(SIZE) --model "$(call model_label,$(COUPLING))" -o $@

# 6. The convergence study (`make -f pipelines/rough3.mk convergence`, docs/fsi.md "Convergence study"):
# the scene's solid ($(OUT)/solid.h5, generated once and shared) under the same load series, the fluid
# at each resolution of CONV_GRIDS (FLUID_CELLS:LEVELS, coarsest first) with each coupling of
# CONV_COUPLINGS, Reynolds on every state's deformed geometry; scripts/rough3_convergence.py writes
# $(OUT)/convergence.json (per load step: flow per plane and in total, hydraulic and mean mechanical
# aperture, contact fraction, observed order, Richardson value and GCI band) and convergence.png.
# Grid k of coupling C lives in $(OUT)/convergence/C_gK/ (fluid_box, fluid, step_NNN, fsi_reynolds_NNN).
ifeq ($(SIZE),study)
  # h 0.375, 0.273, 0.19 mm (ratios 1.375, 1.45; the finest is the study pipeline's fluid): a level more
  # (0.094 mm, ~8x the nodes) does not fit a direct solver in memory (docs/fsi.md, "Convergence study")
  CONV_GRIDS ?= 16,8,8:1 22,11,11:1 16,8,8:2
else
  # the pipeline's fluid with a level less and a level more: refinement ratio 2 (CI: h at the fractures
  # 0.75, 0.375, 0.19 mm; paper: 1, 0.5, 0.25 mm; a scene file's FLUID_CELLS and LEVELS likewise)
  CONV_GRIDS ?= $(FLUID_CELLS):$(shell expr $(LEVELS) - 1) $(FLUID_CELLS):$(LEVELS) $(FLUID_CELLS):$(shell expr $(LEVELS) + 1)
endif
CONV_COUPLINGS ?= $(COUPLING)
CONV_IDS := $(shell seq 0 $(words $(wordlist 2,99,$(CONV_GRIDS))))
conv_dir  = $(OUT)/convergence/$(1)_g$(2)
conv_grid = $(subst :, ,$(word $(shell expr $(1) + 1),$(CONV_GRIDS)))
CONV_DIRS := $(foreach c,$(CONV_COUPLINGS),$(foreach g,$(CONV_IDS),$(call conv_dir,$(c),$(g))))
# the rules of grid $(2) (FLUID_CELLS:LEVELS the grid's word of CONV_GRIDS) with coupling $(1)
define conv_rules
$(call conv_dir,$(1),$(2))/fluid_box.h5:
	mkdir -p $$(@D)
	$(BIN)/box-mesh --quiet --size $(BOX) --cells $(firstword $(call conv_grid,$(2))) -o $$@
$(call conv_dir,$(1),$(2))/fluid.h5: $(call conv_dir,$(1),$(2))/fluid_box.h5 $(OUT)/solid.h5
	$(BIN)/refine-by-indicator --quiet $$^ --levels $(lastword $(call conv_grid,$(2))) $(REFINE_OPTS) -o $$@
$(call conv_dir,$(1),$(2))/step_000.h5: $(OUT)/solid.h5 $(call conv_dir,$(1),$(2))/fluid.h5
	$(call fsi_with,$(1)) $$< --fluid-mesh $$(word 2,$$^) --displace top=free,free,0 --displace bottom=free,free,0 \
	  --load 0 -o $$@ > $$(@:.h5=.log)
$(foreach n,$(wordlist 2,999,$(STEP_IDS)),
$(call conv_dir,$(1),$(2))/step_$(n).h5: $(call conv_dir,$(1),$(2))/step_$(call prev_step,$(n)).h5
	$(call fsi_with,$(1)) $$< --load $(call load_of,$(n)) --displace top=free,free,-$(call load_of,$(n)) \
	  --displace bottom=free,free,$(call load_of,$(n)) -o $$@ > $$(@:.h5=.log))
$(call conv_dir,$(1),$(2))/fsi_reynolds_%.h5: $(call conv_dir,$(1),$(2))/step_%.h5 $(call conv_dir,$(1),$(2))/step_000.h5 $(FRACTURES)
	$(BIN)/solve-reynolds --scene rough3 --size $(BOX) $(FRACTURES) --viscosity $(VISCOSITY) \
	  --pressure upper_left=$(DP) --pressure lower_left=$(DP) --pressure main_right=0 --no-slip front,back \
	  $(REYNOLDS_PAIRS) --closure $$< --closure-reference $$(@D)/step_000.h5 --flow reynolds -o $$@ > $$(@:.h5=.log) 2>&1
endef
$(foreach c,$(CONV_COUPLINGS),$(foreach g,$(CONV_IDS),$(eval $(call conv_rules,$(c),$(g)))))
CONV_FILES := $(foreach d,$(CONV_DIRS),$(foreach n,$(STEP_IDS),$(d)/step_$(n).h5 $(d)/fsi_reynolds_$(n).h5))
# the paper's figures (stress, three planes, closure) of each coupling's finest grid
CONV_FINEST := $(foreach c,$(CONV_COUPLINGS),$(call conv_dir,$(c),$(lastword $(CONV_IDS))))
convergence: $(OUT)/convergence.json $(foreach d,$(CONV_FINEST),$(d)/summary.json)
$(foreach c,$(CONV_COUPLINGS),$(eval $(call conv_dir,$(c),$(lastword $(CONV_IDS)))/summary.json: \
  $(foreach n,$(STEP_IDS),$(call conv_dir,$(c),$(lastword $(CONV_IDS)))/step_$(n).h5 \
  $(call conv_dir,$(c),$(lastword $(CONV_IDS)))/fsi_reynolds_$(n).h5) $(REPORT_SCRIPTS) ; \
	$(PYTHON) scripts/rough3_report.py $$(@D) --steps $(STEPS) --size $(SIZE) \
	  --model "$(call model_label,$(c)), finest fluid grid $(lastword $(CONV_GRIDS))" -o $$@))
$(OUT)/convergence.json: $(CONV_FILES) scripts/rough3_convergence.py scripts/richardson.py
	$(PYTHON) scripts/rough3_convergence.py $(OUT) --size $(SIZE) --steps $(STEPS) --box $(BOX) --dp $(DP) \
	  --viscosity $(VISCOSITY) --grids "$(CONV_GRIDS)" --couplings "$(CONV_COUPLINGS)" -o $@

$(OUT):
	mkdir -p $@

clean:
	rm -rf $(OUT)
