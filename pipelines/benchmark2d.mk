# The paper's 2D benchmark (Sec. "Benchmark problems"): fictitious domain (FD) against body-fitted.
#
#   make -f pipelines/benchmark2d.mk [SIZE=ci|study] [OUT=results/benchmark2d] [BIN=build/bin] [-j2]
#
# Fluid box 10 mm x 5 mm; rigid immersed solid (upper plate, wedge, lower plate) leaving two
# branch channels (30 and 40 degrees) that merge at x = 2 mm into one main channel, all 0.3 mm
# wide; pressure 1 Pa on the left, 0 on the right; no-slip on top and bottom; water. Every
# variable below can be overridden on the command line (docs/pipelines.md).

SIZE ?= ci
OUT  ?= results/benchmark2d
SCENE := benchmark2d
DIM   := 2

# Scene (surf2solid --scene benchmark2d, docs/geometry.md).
LENGTH     ?= 0.01
HEIGHT     ?= 0.005
APERTURE   ?= 3e-4
XI         ?= 0.002
ANGLE_UP   ?= 30
ANGLE_LOW  ?= 40
H_FRACTURE ?= 1e-4
H_FAR      ?= 5e-4
SIZE_ARG    = $(LENGTH),$(HEIGHT)
ANGLES      = $(ANGLE_UP),$(ANGLE_LOW)

# Fluid box: coarse cells of 0.2 mm, so that the main channel's walls (y = 2.35, 2.65 mm) lie on
# grid lines of every level >= 2; LEVELS 3 gives h = 25 um, 12 cells across the aperture.
COARSE_CELLS ?= 50,25
ifeq ($(SIZE),study)
LEVELS    ?= 4
H_FLUID   ?= 9.375e-6
CONV_RUNS ?= 50x25_L2 50x25_L3 50x25_L4 50x25_L5 48x24_L2 48x24_L3 48x24_L4 48x24_L5
else
LEVELS    ?= 3
H_FLUID   ?= 1.875e-5
CONV_RUNS ?=
endif

FD_NO_SLIP = top,bottom
BF_NO_SLIP = walls

# Cross-sections (solve-fluid --flux-plane NAME=POINT,NORMAL, normal along the flow):
# main channel at X_MAIN; each branch perpendicular to its centre line at x = X_BRANCH.
X_MAIN   ?= 0.005
X_BRANCH ?= 0.001
branch_plane = $(shell awk 'BEGIN{pi=atan2(0,-1); a=$(2)*pi/180; s=$(3); x=$(X_BRANCH); \
  y=$(HEIGHT)/2 + s*($(XI)-x)*sin(a)/cos(a); printf "%s=%.10g,%.10g,%.10g,%.10g", "$(1)", x, y, cos(a), -s*sin(a)}')
FLUX_PLANES = main=$(X_MAIN),0,1,0 $(call branch_plane,upper,$(ANGLE_UP),1) $(call branch_plane,lower,$(ANGLE_LOW),-1)

include $(dir $(lastword $(MAKEFILE_LIST)))benchmark-common.mk
