# Builds drumca_step and drumca_run against an installed drumca found by
# pkg-config:
#   make PKG_CONFIG_PATH=PREFIX/lib/pkgconfig
# drumca_step links libdrumca.so (run it with LD_LIBRARY_PATH=PREFIX/lib
# when PREFIX/lib is not a system library directory); drumca_step_static
# links libdrumca.a and its dependencies (pkg-config --static).
CC ?= cc
CFLAGS ?= -std=c11 -O2 -Wall -Wextra
PKG_CONFIG ?= pkg-config
DRUMCA_LIBDIR = $(shell $(PKG_CONFIG) --variable=libdir drumca)

all: drumca_step drumca_step_static drumca_run

drumca_step: drumca_step.c
	$(CC) $(CFLAGS) -o $@ $< $$($(PKG_CONFIG) --cflags --libs drumca)

drumca_run: drumca_run.c
	$(CC) $(CFLAGS) -o $@ $< $$($(PKG_CONFIG) --cflags --libs drumca)

drumca_step_static: drumca_step.c
	$(CC) $(CFLAGS) $$($(PKG_CONFIG) --cflags drumca) -o $@ $< \
	  $(DRUMCA_LIBDIR)/libdrumca.a \
	  $$($(PKG_CONFIG) --static --libs drumca | sed 's/ -ldrumca / /')

clean:
	rm -f drumca_step drumca_step_static drumca_run

.PHONY: all clean
