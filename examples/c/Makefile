# Builds the C example against satisfice's static library. Copy it into a project of your
# own and point SATISFICE at a satisfice checkout (or at wherever you keep the header and the
# library). `make SANITIZE=1` builds with AddressSanitizer and UndefinedBehaviorSanitizer.

SATISFICE ?= ../..
PROFILE ?= release
LIBDIR ?= $(SATISFICE)/target/$(PROFILE)
CFLAGS ?= -O2 -g -Wall -Wextra -Werror -std=c11
ifdef SANITIZE
CFLAGS += -fsanitize=address,undefined -fno-omit-frame-pointer
LDFLAGS += -fsanitize=address,undefined
endif
# What Rust's standard library needs from the system when linked statically.
LDLIBS = $(LIBDIR)/libsatisfice_c.a -lpthread -ldl -lm

book_search: book_search.c $(LIBDIR)/libsatisfice_c.a
	$(CC) $(CFLAGS) -I$(SATISFICE)/capi/include book_search.c -o $@ $(LDFLAGS) $(LDLIBS)

$(LIBDIR)/libsatisfice_c.a:
	cargo build --manifest-path $(SATISFICE)/Cargo.toml -p satisfice-capi $(if $(filter release,$(PROFILE)),--release,)

clean:
	rm -f book_search

.PHONY: clean
