# Builds drumca_step (C++) against an installed drumca found by pkg-config:
#   make PKG_CONFIG_PATH=PREFIX/lib/pkgconfig
# drumca_step links libdrumca.so (run it with LD_LIBRARY_PATH=PREFIX/lib
# when PREFIX/lib is not a system library directory).
CXX ?= c++
CXXFLAGS ?= -std=c++11 -O2 -Wall -Wextra
PKG_CONFIG ?= pkg-config

all: drumca_step

drumca_step: drumca_step.cpp
	$(CXX) $(CXXFLAGS) -o $@ $< $$($(PKG_CONFIG) --cflags --libs drumca)

clean:
	rm -f drumca_step

.PHONY: all clean
