#include "object_array_text.h"

#include <algorithm>
#include <exception>

#include "worker_threads.h"

namespace rt {

namespace {

constexpr std::size_t npos = std::string_view::npos;
constexpr std::string_view kByteOrderMark = "\xEF\xBB\xBF";

bool isJsonSpace(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

std::size_t skipSpace(std::string_view text, std::size_t at) {
    while (at < text.size() && isJsonSpace(text[at])) ++at;
    return at;
}

// Just past the string whose opening quote is text[at], or npos.
std::size_t stringEnd(std::string_view text, std::size_t at) {
    for (++at; at < text.size(); ++at) {
        if (text[at] == '\\') {
            ++at;
        } else if (text[at] == '"') {
            return at + 1;
        }
    }
    return npos;
}

// The first '{' at or after `from` that follows "}" "," (whitespace between
// them allowed): where an entry of an array of objects may start.
std::size_t guessEntryStart(std::string_view text, std::size_t from) {
    for (std::size_t at = from; (at = text.find('{', at)) != npos; ++at) {
        std::size_t before = at;
        while (before > 0 && isJsonSpace(text[before - 1])) --before;
        if (before == 0 || text[before - 1] != ',') continue;
        --before;
        while (before > 0 && isJsonSpace(text[before - 1])) --before;
        if (before > 0 && text[before - 1] == '}') return at;
    }
    return npos;
}

using Entry = ObjectArrayText::Entry;

// An entry that is not plain costs its Entry (about 100 bytes) however short
// its text: "{}," is 3 bytes. Past this many in a range the reader gives up,
// so that a file of them needs no more memory than the text path needs.
constexpr std::size_t kMaxIrregularEntries = 4096;

// One thread's share: entries from `first` on, up to the first that starts
// at or past `limit` (the next range's first) or to the array's ']'.
struct Range {
    std::size_t first = 0;
    std::size_t limit = npos;
    std::vector<Entry> entries;
    std::size_t stop = npos;  // where it stopped: the next range's first entry, or the ']'
    bool closes = false;      // stop is the ']'
    bool ok = false;          // false: something it does not recognise
    std::exception_ptr error; // what a helper thread threw (memory)
};

void readRange(std::string_view text, Range& range) {
    std::size_t irregular = 0;
    for (std::size_t at = range.first;;) {
        if (at >= range.limit) {
            range.stop = at;
            range.ok = true;
            return;
        }
        Entry entry;
        entry.offset = at;
        const std::string_view rest = text.substr(at);
        std::size_t length = 0;
        if ((entry.plain = readPlainObject(rest))) {
            length = entry.plain->length;
        } else if (const std::optional<ValueExtent> extent = valueExtent(rest);
                   extent && ++irregular <= kMaxIrregularEntries) {
            entry.extent = *extent;
            length = extent->length;
        } else {
            return;
        }
        if (range.entries.empty()) {
            // Sized from the first entry, so that a million entries are not copied as the vector grows.
            const std::size_t span = std::min(range.limit, text.size()) - at;
            range.entries.reserve(span / (length + 1) + span / (8 * (length + 1)) + 16);
        }
        range.entries.push_back(entry);
        at = skipSpace(text, at + length);
        if (at >= text.size()) return;
        if (text[at] == ']') {
            range.stop = at;
            range.closes = true;
            range.ok = true;
            return;
        }
        if (text[at] != ',') return;
        at = skipSpace(text, at + 1);
    }
}

}  // namespace

std::optional<ValueExtent> valueExtent(std::string_view text) {
    if (text.empty()) return std::nullopt;
    if (text[0] == '"') {
        const std::size_t end = stringEnd(text, 0);
        if (end == npos) return std::nullopt;
        return ValueExtent{end, 0};
    }
    if (text[0] != '{' && text[0] != '[') {
        std::size_t at = 0;
        while (at < text.size() && !isJsonSpace(text[at]) && text[at] != ',' && text[at] != ']' && text[at] != '}') ++at;
        if (at == 0 || at == text.size()) return std::nullopt;
        return ValueExtent{at, 0};
    }
    std::size_t depth = 0, deepest = 0;
    for (std::size_t at = 0; at < text.size();) {
        const char byte = text[at];
        if (byte == '"') {
            at = stringEnd(text, at);
            if (at == npos) return std::nullopt;
            continue;
        }
        if (byte == '{' || byte == '[') {
            deepest = std::max(deepest, ++depth);
        } else if (byte == '}' || byte == ']') {
            if (--depth == 0) return ValueExtent{at + 1, deepest};
        }
        ++at;
    }
    return std::nullopt;
}

std::optional<std::size_t> findTopLevelValue(std::string_view text, std::string_view key) {
    std::size_t at = skipSpace(text, text.starts_with(kByteOrderMark) ? kByteOrderMark.size() : 0);
    if (at >= text.size() || text[at] != '{') return std::nullopt;
    for (;;) {
        at = skipSpace(text, at + 1);  // past the '{' or the ','
        if (at >= text.size() || text[at] != '"') return std::nullopt;
        const std::size_t end = stringEnd(text, at);
        if (end == npos) return std::nullopt;
        const std::string_view name = text.substr(at + 1, end - at - 2);
        if (name.find('\\') != npos) return std::nullopt;
        at = skipSpace(text, end);
        if (at >= text.size() || text[at] != ':') return std::nullopt;
        at = skipSpace(text, at + 1);
        if (at >= text.size()) return std::nullopt;
        if (name == key) return at;
        const std::optional<ValueExtent> value = valueExtent(text.substr(at));
        if (!value) return std::nullopt;
        at = skipSpace(text, at + value->length);
        if (at >= text.size() || text[at] != ',') return std::nullopt;
    }
}

std::optional<ObjectArrayText> readObjectArrayText(std::string_view text, std::size_t open, unsigned threads,
                                                   std::size_t minRangeBytes) {
    const std::size_t begin = skipSpace(text, open + 1);
    if (begin >= text.size()) return std::nullopt;
    ObjectArrayText out;
    if (text[begin] == ']') {
        out.close = begin;
        return out;
    }
    // The first range starts at the first entry, each further one at its
    // guess past an equal share of the bytes (the text after the array too,
    // which is small; a range that starts there is never used).
    const std::size_t bytes = text.size() - begin;
    const std::size_t count = std::clamp<std::size_t>(bytes / std::max<std::size_t>(minRangeBytes, 1), 1,
                                                      std::max(threads, 1u));
    std::vector<Range> ranges(1);
    ranges[0].first = begin;
    for (std::size_t k = 1; k < count; ++k) {
        const std::size_t guess = guessEntryStart(text, begin + bytes / count * k);
        if (guess == npos) break;
        if (guess <= ranges.back().first) continue;
        ranges.back().limit = guess;
        ranges.emplace_back().first = guess;
    }
    forEachRange(ranges.size(), [&](std::size_t k) {
        try {
            readRange(text, ranges[k]);
        } catch (...) {
            ranges[k].ok = false;
            ranges[k].error = std::current_exception();
        }
    });
    for (std::size_t k = 0; k < ranges.size(); ++k) {
        Range& range = ranges[k];
        if (range.error) std::rethrow_exception(range.error);  // out of memory: the caller gives up
        if (!range.ok) return std::nullopt;
        out.ranges.push_back(std::move(range.entries));
        if (range.closes) {
            out.close = range.stop;
            return out;
        }
        if (k + 1 == ranges.size() || range.stop != ranges[k + 1].first) return std::nullopt;
    }
    return std::nullopt;
}

}  // namespace rt
