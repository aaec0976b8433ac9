/* SPDX-License-Identifier: GPL-3.0-or-later */
/* jemalloc's compiled-in options, read when it starts (before main):
 * transparent huge pages for its memory, and freed pages kept for reuse for
 * 10 s. On virtual machines a first touch of a 4 KiB page costs about 15 us
 * (measured on the 2-core development machine: 780 ms to fault in 200 MB),
 * so a large mesh spent most of its reading, sanitizing and writing time in
 * page faults; with huge pages it takes a third of the time. A user's own
 * MALLOC_CONF still applies on top of these. Output does not depend on the
 * allocator. */
const char* malloc_conf = "thp:always,metadata_thp:auto,dirty_decay_ms:10000";
