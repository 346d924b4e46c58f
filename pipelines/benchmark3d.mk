# The paper's 3D benchmark (Sec. "Benchmark problems"): fictitious domain (FD) against body-fitted.
#
#   make -f pipelines/benchmark3d.mk [SIZE=ci|study] [OUT=results/benchmark3d] [BIN=build/bin] [-j2]
#
# The 2D section in the x-z plane (z across the channels, branch angles 30 and 40 degrees, 0.3 mm
# channels merging at x = 2 mm) extruded along y over the box width W; the channels span the whole
# width. Pressure 1 Pa on the left, 0 on the right; no-slip on the lateral box sides (top, bottom,
# front, back); water. The paper's box is 10 x 5 x 5 mm (WIDTH = 0.005, SIZE=paper); the CI and
# study sizes keep its length, height and channels and take a slice of the width (docs/pipelines.md).

SIZE ?= ci
OUT  ?= results/benchmark3d
SCENE := benchmark3d
DIM   := 3

# Scene (surf2solid --scene benchmark3d, docs/geometry.md).
LENGTH     ?= 0.01
HEIGHT     ?= 0.005
APERTURE   ?= 3e-4
XI         ?= 0.002
ANGLE_UP   ?= 30
ANGLE_LOW  ?= 40
H_FRACTURE ?= 1.5e-4
H_FAR      ?= 5e-4
ANGLES      = $(ANGLE_UP),$(ANGLE_LOW)

# Fluid box: coarse cells of 0.2 mm (the main channel's walls z = 2.35, 2.65 mm on grid lines of
# every level >= 2); LEVELS 2 gives h = 50 um (the paper's 3D h_f), 6 cells across the aperture.
# SIZE=paper: coarse cells of 0.1 mm and 1 level, the same h_f = 50 um where the flow is, coverage
# threshold 0.9: 543 999 fluid nodes against the paper's 534 455 (+1.8 %); 0.2 mm / 2 levels gave
# 388 759, the rock far from the channels being coarser (docs/scale.md).
ifeq ($(SIZE),paper)
WIDTH        ?= 0.005
COARSE_CELLS ?= 100,50,50
LEVELS       ?= 1
REFINE_THRESHOLD ?= 0.9
H_FLUID      ?= 5e-5
LINEAR_SOLVER ?= gmres-bilu0
else ifeq ($(SIZE),study)
WIDTH        ?= 0.001
COARSE_CELLS ?= 50,5,25
LEVELS       ?= 2
H_FLUID      ?= 5e-5
else
WIDTH        ?= 0.0004
COARSE_CELLS ?= 50,2,25
LEVELS       ?= 2
H_FLUID      ?= 3.75e-5
endif
SIZE_ARG = $(LENGTH),$(WIDTH),$(HEIGHT)
CONV_RUNS ?=
BF_EXTRAPOLATE ?= yes

FD_NO_SLIP = top,bottom,front,back
BF_NO_SLIP = walls

# Cross-sections (normal along the flow): the main channel at X_MAIN (the paper's x = 5 mm) and
# each branch perpendicular to its centre line at x = X_BRANCH (planes containing the y axis).
X_MAIN   ?= 0.005
X_BRANCH ?= 0.001
branch_plane = $(shell awk 'BEGIN{pi=atan2(0,-1); a=$(2)*pi/180; s=$(3); x=$(X_BRANCH); \
  z=$(HEIGHT)/2 + s*($(XI)-x)*sin(a)/cos(a); \
  printf "%s=%.10g,%.10g,%.10g,%.10g,0,%.10g", "$(1)", x, $(WIDTH)/2, z, cos(a), -s*sin(a)}')
FLUX_PLANES = main=$(X_MAIN),0,0,1,0,0 $(call branch_plane,upper,$(ANGLE_UP),1) $(call branch_plane,lower,$(ANGLE_LOW),-1)

include $(dir $(lastword $(MAKEFILE_LIST)))benchmark-common.mk
