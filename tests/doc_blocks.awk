# doc_blocks.awk - splits the fenced code blocks of Markdown files into one file each, for
# tests/check_docs.sh and tests/check_figures.sh. Usage:
#   awk -v out=DIR -f tests/doc_blocks.awk FILE.md ...
# Block k of FILE.md starting at line L (its opening fence) becomes DIR/NNN_FILE.md_L.LANG
# (NNN counts blocks over all files, in order; "/" in FILE becomes "_"), with LANG sh, sql or
# python; a block whose info string has a second word `norun` becomes ...LANG.norun. The
# fence's info string must be one of: sh, sql, python (run), text (output, not run), each
# optionally followed by `norun`; a text block is written too (...text), for the check that
# compares printed output with a query's (check_figures.sh). Anything else, a bare ```
# included, goes to DIR/errors as "FILE:LINE: ..." so that a command can not hide from the
# check in an unmarked block.
# Indented code blocks (a formula in CAMPAIGNS.md or ADAPTIVE.md) are not commands and are ignored.
FNR == 1 {
    if (inb) printf "%s: a fence is not closed\n", prev > (out "/errors")
    inb = 0; prev = FILENAME; name = FILENAME; gsub("/", "_", name)
}
/^```/ {
    if (inb) { inb = 0; if (dest != "") close(dest); next }
    inb = 1; dest = ""
    info = substr($0, 4); nw = split(info, w, " ")
    lang = w[1]; mod = (nw >= 2) ? w[2] : ""
    if (nw > 2 || (mod != "" && mod != "norun") ||
        (lang != "sh" && lang != "sql" && lang != "python" && lang != "text")) {
        printf "%s:%d: fence '%s': say sh, sql, python or text, optionally followed by norun\n",
               FILENAME, FNR, $0 > (out "/errors")
        next
    }
    n++
    dest = sprintf("%s/%03d_%s_%d.%s%s", out, n, name, FNR, lang, mod == "" ? "" : ".norun")
    printf "" > dest
    next
}
inb && dest != "" { print > dest }
END { if (inb) printf "%s: a fence is not closed\n", FILENAME > (out "/errors") }
