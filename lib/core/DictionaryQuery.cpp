#include "core/DictionaryQuery.h"

#include "core/Error.h"

namespace spindrift {

namespace {

/// The entry `key` of `d`, also in OpenFOAM's dotted form `a.b.c` (as foamDictionary).
std::string entryPath(const Dictionary& d, const std::string& key) {
    if (d.found(key) || key.find('.') == std::string::npos) {
        return key;
    }
    std::string slashed = key;
    for (char& c : slashed) {
        c = c == '.' ? '/' : c;
    }
    return d.found(slashed) ? slashed : key;
}

void printKeywords(const Dictionary& d, bool withHeader, std::ostream& out) {
    if (withHeader && d.header()) {
        out << "FoamFile\n";
    }
    for (const std::string& k : d.keys()) {
        out << k << '\n';
    }
}

void printWhole(const Dictionary& d, std::ostream& out) {
    if (d.header()) {
        Dictionary header;
        header.set("FoamFile", *d.header());
        out << header.str() << '\n';
    }
    out << d.str();
}

void printEntry(
    const Dictionary& d, const std::string& key, bool valueOnly, bool keywords, std::ostream& out) {
    const std::string path = entryPath(d, key);
    const std::string last = path.substr(path.rfind('/') + 1);
    if (d.isDict(path)) {
        const Dictionary& sub = d.subDict(path);
        if (keywords) {
            printKeywords(sub, false, out);
        } else if (valueOnly) {
            out << "{\n" << sub.str() << "}\n";
        } else {
            Dictionary wrapper;
            wrapper.set(last, sub);
            out << wrapper.str();
        }
        return;
    }
    const std::vector<Token>& tokens = d.tokens(path);
    if (keywords) {
        throw Error::at(d.location(path), d.scopedKey(path),
                        "-keywords: expected a dictionary, found " + describeTokens(tokens));
    }
    if (valueOnly) {
        out << joinTokens(tokens) << '\n';
        return;
    }
    Dictionary wrapper;
    wrapper.setTokens(last, tokens);
    out << wrapper.str();
}

/// "a/b=value" split at the first '='.
std::pair<std::string, std::string> assignment(const std::string& text) {
    const std::size_t eq = text.find('=');
    if (eq == std::string::npos || eq == 0) {
        throw Error("-set: expected \"key=value\" (a path a/b/c for nested keys), found '" + text +
                    "'");
    }
    return {text.substr(0, eq), text.substr(eq + 1)};
}

}  // namespace

void DictionaryQuery::print(const Dictionary& d, std::ostream& out) const {
    if (entry) {
        printEntry(d, *entry, valueOnly, keywords, out);
    } else if (valueOnly) {
        throw Error("-value: expected -entry KEY with it, found none");
    } else if (keywords) {
        printKeywords(d, true, out);
    } else {
        printWhole(d, out);
    }
}

void editDictionaryFile(const std::filesystem::path& file,
                        const std::optional<std::string>& set,
                        const std::optional<std::string>& remove) {
    Dictionary raw = Dictionary::read(file, ReadOptions{false});
    if (set) {
        const auto [key, value] = assignment(*set);
        raw.setFromText(key, value, ReadOptions{false});
    }
    if (remove) {
        const std::string& key = *remove;
        if (!raw.found(key)) {
            // Fails with the missing-key message, naming the keys that exist.
            raw.tokens(key);
        }
        raw.remove(key);
    }
    // Validate before replacing anything: the edited text must read, expanded.
    try {
        Dictionary::parse(raw.str(), file.string());
    } catch (const Error& e) {
        throw Error(std::string("the edited file would not read, so it is left as it "
                                "was: ") +
                    e.what());
    }
    const std::string className = raw.header() && raw.header()->found("class")
                                      ? raw.header()->get<std::string>("class")
                                      : std::string("dictionary");
    raw.write(file, className);
}

}  // namespace spindrift
