# SPDX-License-Identifier: GPL-3.0-or-later
# pipelines/common.mk: what every pipeline shares (included once by each of them).
ifndef COMMON_MK_INCLUDED
COMMON_MK_INCLUDED := 1

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
# A failed recipe never leaves its target behind; intermediate files are kept.
.DELETE_ON_ERROR:
.SECONDARY:
.SUFFIXES:
MAKEFLAGS += --no-builtin-rules

PIPELINES := $(patsubst %/,%,$(dir $(lastword $(MAKEFILE_LIST))))
ROOT      := $(abspath $(PIPELINES)/..)
## Every pipeline:
##   BIN=<dir>          the tomodem executables   [build/bin; installed: <prefix>/bin]
# In the source tree the tools are in build/bin; installed, pipelines/ is
# <prefix>/share/tomodem/pipelines and the tools are in <prefix>/bin.
BIN ?= $(if $(wildcard $(ROOT)/CMakeLists.txt),$(ROOT)/build/bin,$(abspath $(ROOT)/../../bin))

.PHONY: FORCE help

# A stage depends on its tool's content hash, $(OUT)/.tool-hashes/<tool>.sha256, not on the
# executable: pipelines/tool-content-hash hashes it with its commit stamp zeroed, and the file is
# rewritten only when the hash changes. So a rebuild that stamps another commit into a tool and
# changes none of its code (a commit elsewhere) leaves its results standing; a changed tool
# reruns what it made. $(call tool,NAME) is that prerequisite; $(call tool_rules,NAMES) writes
# their rules (once each) where OUT is known.
tool = $(OUT)/.tool-hashes/$(1).sha256
define tool_rule
ifndef tool_rule_$(1)
tool_rule_$(1) := 1
$(call tool,$(1)): $(BIN)/$(1)
	@mkdir -p $$(@D)
	@$(PIPELINES)/tool-content-hash $$< > $$@.tmp
	@if cmp -s $$@.tmp $$@; then rm $$@.tmp; else mv $$@.tmp $$@; fi
endif
endef
tool_rules = $(foreach t,$(1),$(eval $(call tool_rule,$(t))))

##   TOOL_WARNINGS=show|keep  warnings of dem-run and extract-curves as they come, or kept in
##                      <target>.warnings for a summary at the end (demo.mk)      [show]
TOOL_WARNINGS ?= show
# Appended to a tool's command. The pipelines run the tools with -q, so what they print on
# stderr is warnings; with TOOL_WARNINGS=keep it goes to <target>.warnings, and to the terminal
# after all if the tool fails, so an error is never hidden.
keep_warnings = $(if $(filter keep,$(TOOL_WARNINGS)),\
  2>'$@.warnings' || { status=$$?; cat '$@.warnings' >&2; exit $$status; })

empty :=
space := $(empty) $(empty)
comma := ,
tab := $(empty)	$(empty)
define newline


endef

# Paths and parameters reach Make's rule lines and the shell unquoted, where Make splits words
# at blanks, reads ; # $ : % = | ( ) as its own syntax and globs * ? [ ], and the shell reads
# the rest of these; quoting cannot survive both, so such values are refused before any rule
# or $(shell) runs. Letters of every script (UTF-8) are fine.
hash := \#
dollar := $$
open := (
close := )
make_shell_specials := ; $(hash) $(dollar) ' " ` \ | & < > $(open) $(close) [ ] { } * ? !
# In a rule's targets and prerequisites (paths) Make also reads these; a parameter such as a
# fit range (0.1:0.4) only reaches recipes.
rule_specials := : % =
# $(call specials_in,TEXT[,MORE]): the characters of TEXT that Make or the shell would read.
specials_in = $(strip $(foreach c,$(make_shell_specials) $(2),$(if $(findstring $(c),$(1)),$(c))) \
  $(if $(findstring $(newline),$(1)),newline) $(if $(findstring $(tab),$(1)),tab))
path_specials_in = $(call specials_in,$(1),$(rule_specials))
printable = $(subst $(newline),\n,$(subst $(tab),\t,$(1)))
refuse = $(error $(1)='$(call printable,$(2))': $(3); choose another name)
# $(call yes_or_no,VAR): stops unless VAR is yes or no.
yes_or_no = $(if $(filter-out yes no,$($(1))),$(error $(1)='$(call printable,$($(1)))': \
  choose yes or no))
# $(call check_words,VAR): each blank-separated word of VAR free of those characters.
check_words = $(if $(call specials_in,$(value $(1)),$(2)),$(call refuse,$(1),$(value $(1)),$(strip \
  Make or the shell would read its $(call specials_in,$(value $(1)),$(2)))))
# $(call check_path,VAR): also one word, not read as an option (-) or a home folder (~).
check_path = $(call check_words,$(1),$(rule_specials))$(if $(findstring $(space),$(value $(1))),\
  $(call refuse,$(1),$(value $(1)),Make splits a path at its blanks))$(if $(filter -% ~%,\
  $(value $(1))),$(call refuse,$(1),$(value $(1)),a leading - or ~ would be read as an option \
  or a home folder $(open)write ./$(value $(1))$(close)))
# Lists of paths (one path per word).
check_paths = $(call check_words,$(1),$(rule_specials))$(if $(filter -% ~%,$(value $(1))),\
  $(call refuse,$(1),$(value $(1)),a path with a leading - or ~ would be read as an option or \
  a home folder $(open)write ./<path>$(close)))
path_variables := OUT SCAN LABELS AGGREGATE_IDS BIN RESULTS_DIR TESTS_DIR CURVES_DIR FIGURES_DIR REPORT_OUT \
  MATERIALS_MODEL MATERIALS_MORTAR MATERIALS_AGGREGATE MATERIALS_INTERFACE TARGETS_MORTAR TARGETS_ROCK
# Regular expressions, which reach the shell single-quoted ($(call shell_quote,...)).
pattern_variables := DEMO_EXPECTED_WARNINGS
shell_quote = '$(subst ','\'',$(1))'
# Every value given on the command line or in the environment for a pipeline variable, and the
# pipelines' own folder. The values set in the pipelines themselves are safe (and may hold $).
$(foreach v,$(filter-out $(pattern_variables),$(.VARIABLES)),\
  $(if $(filter command line,$(origin $(v))),\
  $(if $(filter $(path_variables),$(v)),$(call check_path,$(v)),\
  $(if $(filter EXPERIMENTAL_%,$(v)),$(call check_paths,$(v)),$(call check_words,$(v))))))
$(foreach v,$(path_variables),$(if $(filter environment%,$(origin $(v))),$(call check_path,$(v))))
$(if $(call path_specials_in,$(PIPELINES)),$(error the pipelines are in '$(PIPELINES)', a path \
  with $(call path_specials_in,$(PIPELINES)) that Make cannot use: move or install them elsewhere))
# A documented parameter (a `##   NAME` line of the pipelines), or its per-test form NAME_<test>,
# set in the environment reaches the rules as well once a pipeline reads it: checked as the
# command line's are. (The environment's other variables are passed through, never expanded.)
documented_parameters := $(sort $(shell sed -n 's/^##   \([A-Z][A-Z0-9_]*[A-Z0-9]\)_*[=< ].*/\1/p' \
  $(wildcard $(PIPELINES)/*.mk)))
$(foreach v,$(filter-out $(path_variables) $(pattern_variables),$(foreach p,$(documented_parameters),\
  $(filter $(p) $(p)_%,$(.VARIABLES)))),\
  $(if $(filter environment%,$(origin $(v))),$(call check_words,$(v))))
# A regular expression may hold a $ (an anchor), but not a Make reference, which would run.
$(foreach v,$(pattern_variables),$(if $(filter command line environment%,$(origin $(v))),\
  $(if $(or $(findstring $$$(open),$(value $(v))),$(findstring $${,$(value $(v)))),\
  $(call refuse,$(v),$(value $(v)),Make would expand and run its $$$(open) or $${))))

# A test's name gives its loading: uc, ut, hydro, hydrocycle, oedo, tx<N> (triaxial at N MPa). Names come from
# the command line and from folder names (curves.mk), so a name is checked before it reaches
# $(shell) or a rule.
is_mpa = $(and $(1),$(filter-out .%,$(1)),$(if $(filter-out .,$(call without_digits,$(1))),,yes))
without_digits = $(subst 0,,$(subst 1,,$(subst 2,,$(subst 3,,$(subst 4,,$(subst 5,,$(subst 6,,\
  $(subst 7,,$(subst 8,,$(subst 9,,$(1)))))))))))
# hydrocycle (hydrostatic with an unloading cycle) and oedo (oedometric) are loading paths.
path_test_names := hydrocycle oedo
test_type = $(strip $(if $(filter uc,$(1)),uniaxial_compression,\
              $(if $(filter ut,$(1)),uniaxial_tension,\
              $(if $(filter hydro,$(1)),hydrostatic,\
              $(if $(filter $(path_test_names),$(1)),path,\
              $(if $(and $(filter tx%,$(1)),$(call is_mpa,$(patsubst tx%,%,$(1)))),triaxial,\
              $(error test '$(call printable,$(1))': its name must be uc, ut, hydro, hydrocycle, \
                oedo or tx<MPa>)))))))
# The triaxial tests of $(1) sorted by confinement with sort's flags $(2) (-g, -gr).
triaxial_by_confinement = $(if $(filter tx%,$(1)),$(addprefix tx,$(shell printf '%s\n' \
  $(patsubst tx%,%,$(filter tx%,$(1))) | sort $(2))))
# uc, ut, hydro, hydrocycle and oedo first, then the triaxial tests by increasing confinement.
order_tests = $(foreach t,$(1),$(if $(call test_type,$(t)),))$(filter uc,$(1)) $(filter ut,$(1)) \
  $(filter hydro,$(1)) $(filter $(path_test_names),$(1)) $(call triaxial_by_confinement,$(1),-g)

# The order make -jN starts the tests in: the longest first (the triaxial tests by decreasing
# confinement, then the loading paths, then the rest), so that the longest does not start last
# and finish alone on one core (the campaign's wall time, issue 11).
longest_first = $(call triaxial_by_confinement,$(1),-gr) $(filter $(path_test_names),$(1)) \
  $(filter-out tx% $(path_test_names),$(1))

# Recipe of a stage's parameter file: $(call write_params,WORDS) keeps the target equal to
# WORDS, one per line, and touches it only when they change, so the stages that depend on it
# rerun exactly when one of their parameters changed (here or on the command line).
define write_params
	@mkdir -p $(@D)
	@printf '%s\n' $(1) > $@.new
	@if cmp -s $@.new $@; then rm $@.new; else mv $@.new $@; fi
endef

##   help               this list
unique = $(if $(1),$(firstword $(1)) $(call unique,$(filter-out $(firstword $(1)),$(1))))
help:
	@sed -n 's/^## \{0,1\}//p' $(call unique,$(PIPELINES)/common.mk $(MAKEFILE_LIST))

endif
