#include "stage_syntax.hpp"

#include "input_file.hpp"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <set>

namespace troupe {

namespace fs = std::filesystem;

const StageProperty* StageEntity::find(const std::string& name) const {
    for (const StageProperty& p : properties)
        if (p.name == name) return &p;
    return nullptr;
}

bool StageEntity::is_a(const std::string& name) const {
    if (type == name) return true;
    for (const std::string& d : defines)
        if (d == name) return true;
    return false;
}

namespace {

enum class Tok { Word, Number, String, Open, Close, OpenTuple, CloseTuple };

struct Token {
    Tok kind;
    std::string text;
    double number = 0;
    StageWhere where;
};

[[noreturn]] void fail(const StageWhere& at, const std::string& word, const std::string& what) {
    throw StageSyntaxError(at.at() + ": " + (word.empty() ? "" : "'" + word + "': ") + what);
}

std::string shown(char c) {
    if (std::isprint(static_cast<unsigned char>(c))) return std::string(1, c);
    char buf[8];
    std::snprintf(buf, sizeof buf, "\\x%02x", static_cast<unsigned char>(c));
    return buf;
}

// Splits files into tokens, reading includes where they stand (as Stage does).
class Lexer {
public:
    Lexer(const StageLimits& limits, StageDocument& doc) : limits_(limits), doc_(doc) {}

    void lex_file(const std::string& path, const StageWhere* from, int depth, const std::string& written = "") {
        const std::string& word = written.empty() ? path : written;
        std::error_code ec;
        const fs::path canonical = fs::weakly_canonical(fs::absolute(path), ec);
        const std::string key = ec ? path : canonical.string();
        for (const std::string& open : open_files_)
            if (open == key) fail(*from, word, "includes itself (an include cycle)");
        if (included_.count(key)) {
            doc_.warnings.push_back(from->at() + ": warning: '" + word + "': already included; read once");
            return;
        }
        if (depth > limits_.max_include_depth)
            fail(*from, word, "includes nest deeper than " + std::to_string(limits_.max_include_depth) + " files");
        if (included_.size() >= limits_.max_files) fail(*from, word, "more than " + std::to_string(limits_.max_files) + " files included");
        std::string text;
        try {
            text = read_input_file(path, limits_.max_total_bytes - std::min(total_bytes_, limits_.max_total_bytes),
                                   from ? "the included file" : "the Stage world file");
        } catch (const InputFileError& e) {
            if (from) fail(*from, "include", e.what());
            throw StageSyntaxError(e.what());
        }
        included_.insert(key);
        lex_text(text, path, from ? root_dir_ : fs::path(path).parent_path().string(), depth);
    }

    void lex_text(const std::string& text, const std::string& name, const std::string& dir, int depth) {
        if (depth == 0) root_dir_ = dir;  // every include is read relative to the world file's folder, as Stage reads it
        total_bytes_ += text.size();
        if (total_bytes_ > limits_.max_total_bytes)
            fail({name, 1}, "", "the world and its includes exceed " + std::to_string(limits_.max_total_bytes) + " bytes");
        open_files_.push_back(name);
        std::error_code ec;
        const fs::path canonical = fs::weakly_canonical(fs::absolute(name), ec);
        if (!ec) open_files_.back() = canonical.string();
        int line = 1;
        std::size_t i = 0;
        const std::size_t n = text.size();
        while (i < n) {
            const char c = text[i];
            const StageWhere at{name, line};
            if (c == '\n') { ++line; ++i; continue; }
            if (c == '\r') { ++line; ++i; if (i < n && text[i] == '\n') ++i; continue; }
            if (c == ' ' || c == '\t' || c == '\f' || c == '\v') { ++i; continue; }
            if (c == '#') { while (i < n && text[i] != '\n' && text[i] != '\r') ++i; continue; }
            if (std::isalpha(static_cast<unsigned char>(c))) {
                std::size_t j = i;
                while (j < n && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '.' || text[j] == '-' ||
                                 text[j] == '_' || text[j] == '[' || text[j] == ']'))
                    ++j;
                std::string word = text.substr(i, j - i);
                check_length(at, word);
                i = j;
                if (word == "include") {
                    while (i < n && (text[i] == ' ' || text[i] == '\t')) ++i;
                    if (i >= n || text[i] != '"') fail(at, "include", "needs a file name in quotes: include \"file.inc\"");
                    const std::string file = read_string(text, i, at);
                    if (!limits_.allow_includes) fail(at, "include", "includes are not read here (no folder to read '" + file + "' from)");
                    if (file.empty()) fail(at, "include", "the file name is empty");
                    const std::string path = fs::path(file).is_absolute() ? file : (fs::path(root_dir_) / file).string();
                    lex_file(path, &at, depth + 1, file);
                    continue;
                }
                push({Tok::Word, std::move(word), 0, at});
                continue;
            }
            if (std::isdigit(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.') {
                std::size_t j = i;
                while (j < n && (std::isdigit(static_cast<unsigned char>(text[j])) || text[j] == '+' || text[j] == '-' || text[j] == '.' ||
                                 ((text[j] == 'e' || text[j] == 'E') && j > i)))
                    ++j;
                const std::string word = text.substr(i, j - i);
                check_length(at, word);
                char* end = nullptr;
                const double v = std::strtod(word.c_str(), &end);
                if (end != word.c_str() + word.size() || !std::isfinite(v)) fail(at, word, "is not a number");
                push({Tok::Number, word, v, at});
                i = j;
                continue;
            }
            if (c == '"') {
                std::string s = read_string(text, i, at);
                push({Tok::String, std::move(s), 0, at});
                continue;
            }
            if (c == '(') { push({Tok::Open, "(", 0, at}); ++i; continue; }
            if (c == ')') { push({Tok::Close, ")", 0, at}); ++i; continue; }
            if (c == '[') { push({Tok::OpenTuple, "[", 0, at}); ++i; continue; }
            if (c == ']') { push({Tok::CloseTuple, "]", 0, at}); ++i; continue; }
            fail(at, "", "unexpected character '" + shown(c) + "'");
        }
        open_files_.pop_back();
    }

    std::vector<Token> tokens;

private:
    void check_length(const StageWhere& at, const std::string& word) const {
        if (word.size() > limits_.max_token_chars)
            fail(at, word.substr(0, 32) + "...", "a word longer than " + std::to_string(limits_.max_token_chars) + " characters");
    }
    std::string read_string(const std::string& text, std::size_t& i, const StageWhere& at) const {
        const std::size_t start = ++i;
        while (i < text.size() && text[i] != '"' && text[i] != '\n' && text[i] != '\r') ++i;
        if (i >= text.size() || text[i] != '"') fail(at, "\"", "unterminated string (a string ends on the line it starts)");
        std::string s = text.substr(start, i - start);
        check_length(at, s);
        ++i;
        return s;
    }
    void push(Token t) {
        if (tokens.size() >= limits_.max_tokens) fail(t.where, "", "more than " + std::to_string(limits_.max_tokens) + " tokens");
        tokens.push_back(std::move(t));
    }

    const StageLimits& limits_;
    StageDocument& doc_;
    std::size_t total_bytes_ = 0;
    std::string root_dir_;
    std::vector<std::string> open_files_;
    std::set<std::string> included_;
};

struct Define {
    std::string parent;
    std::size_t begin, end;  // the body's tokens
    StageWhere where;
};

class Parser {
public:
    Parser(const std::vector<Token>& tokens, const StageLimits& limits) : t_(tokens), limits_(limits) { match_brackets(); }

    StageEntity parse() {
        StageEntity world;
        world.type = "world";
        world.where = t_.empty() ? StageWhere{} : t_.front().where;
        std::size_t i = 0;
        while (i < t_.size()) {
            const Token& tok = t_[i];
            if (tok.kind == Tok::Word && tok.text == "define") {
                i = read_define(i);
                continue;
            }
            i = statement(i, t_.size(), world, 0);
        }
        return world;
    }

private:
    // Pairs every ( with its ) and checks that tuples hold only numbers and strings.
    void match_brackets() {
        match_.assign(t_.size(), 0);
        std::vector<std::size_t> open;
        for (std::size_t i = 0; i < t_.size(); ++i) {
            switch (t_[i].kind) {
            case Tok::Open:
                open.push_back(i);
                if (open.size() > kMaxNesting)
                    fail(t_[i].where, "(", "models nest deeper than " + std::to_string(kMaxNesting) + " levels");
                break;
            case Tok::Close:
                if (open.empty()) fail(t_[i].where, ")", "closes nothing (no '(' before it)");
                match_[open.back()] = i;
                open.pop_back();
                break;
            case Tok::OpenTuple: {
                std::size_t j = i + 1;
                while (j < t_.size() && (t_[j].kind == Tok::Number || t_[j].kind == Tok::String)) ++j;
                if (j >= t_.size() || t_[j].kind != Tok::CloseTuple)
                    fail(t_[i].where, "[", j >= t_.size() ? "the tuple is never closed with ']'"
                                                          : "a tuple holds only numbers and strings (found '" + t_[j].text + "')");
                match_[i] = j;
                i = j;
                break;
            }
            case Tok::CloseTuple: fail(t_[i].where, "]", "closes no tuple");
            default: break;
            }
        }
        if (!open.empty()) fail(t_[open.back()].where, "(", "is never closed with ')'");
    }

    std::size_t read_define(std::size_t i) {
        const StageWhere at = t_[i].where;
        if (i + 3 >= t_.size() || t_[i + 1].kind != Tok::Word || t_[i + 2].kind != Tok::Word || t_[i + 3].kind != Tok::Open)
            fail(at, "define", "is written define NAME PARENT ( ... )");
        const std::string& name = t_[i + 1].text;
        if (name == "define" || name == "include") fail(at, name, "cannot be defined");
        if (defines_.count(name))
            fail(at, name, "is defined twice (first at " + defines_.at(name).where.at() + ")");
        const std::size_t close = match_[i + 3];
        defines_[name] = Define{t_[i + 2].text, i + 4, close, at};
        return close + 1;
    }

    void count_work(const StageWhere& at, std::size_t n) {
        work_ += n;
        if (work_ > kMaxWork) fail(at, "", "the defines expand to too much (more than " + std::to_string(kMaxWork) + " tokens read)");
    }

    // The entity `word ( ... )` before its own body: its define's entity, or a plain one.
    StageEntity instantiate(const std::string& word, const StageWhere& at, int depth) {
        if (++entities_ > limits_.max_entities)
            fail(at, word, "more than " + std::to_string(limits_.max_entities) + " entities (with the defines expanded)");
        const auto d = defines_.find(word);
        if (d == defines_.end()) {
            StageEntity e;
            e.type = word;
            e.where = at;
            return e;
        }
        if (depth > limits_.max_define_depth)
            fail(at, word, "defines nest deeper than " + std::to_string(limits_.max_define_depth) + " levels");
        for (const std::string& s : expanding_)
            if (s == word) fail(d->second.where, word, "is defined in terms of itself (a define cycle)");
        expanding_.push_back(word);
        const Nesting level(*this, at);
        StageEntity e = instantiate(d->second.parent, d->second.where, depth + 1);
        e.defines.insert(e.defines.begin(), word);
        body(d->second.begin, d->second.end, e, depth + 1);
        expanding_.pop_back();
        e.where = at;
        return e;
    }

    void body(std::size_t begin, std::size_t end, StageEntity& into, int depth) {
        count_work(begin < t_.size() ? t_[begin].where : into.where, end - begin);
        std::size_t i = begin;
        while (i < end) i = statement(i, end, into, depth);
    }

    // One `word value`, `word [ ... ]` or `word ( ... )` from i; returns the index after it.
    std::size_t statement(std::size_t i, std::size_t end, StageEntity& into, int depth) {
        const Token& w = t_[i];
        if (w.kind != Tok::Word) fail(w.where, w.text, "expected a property or a model name here");
        if (w.text == "define") fail(w.where, "define", "a define stands at the top level, not inside ( ... )");
        if (i + 1 >= end) fail(w.where, w.text, "needs a value or ( ... )");
        const Token& next = t_[i + 1];
        switch (next.kind) {
        case Tok::Open: {
            const std::size_t close = match_[i + 1];
            const Nesting level(*this, w.where);
            StageEntity child = instantiate(w.text, w.where, depth);
            body(i + 2, close, child, depth);
            into.children.push_back(std::move(child));
            return close + 1;
        }
        case Tok::Number:
        case Tok::String: {
            StageProperty p{w.text, {value_of(next)}, false, w.where};
            set(into, std::move(p));
            return i + 2;
        }
        case Tok::OpenTuple: {
            const std::size_t close = match_[i + 1];
            StageProperty p{w.text, {}, true, w.where};
            for (std::size_t j = i + 2; j < close; ++j) p.values.push_back(value_of(t_[j]));
            set(into, std::move(p));
            return close + 1;
        }
        default: fail(w.where, w.text, "needs a value (a number, a \"string\" or [ ... ]) or ( ... ); found '" + next.text + "'");
        }
    }

    static StageValue value_of(const Token& t) { return {t.kind == Tok::String, t.text, t.number}; }

    // A later property of the same name replaces the earlier one in place. The
    // search is linear, so a model holds at most kMaxProperties distinct names.
    static void set(StageEntity& e, StageProperty p) {
        for (StageProperty& q : e.properties)
            if (q.name == p.name) {
                q = std::move(p);
                return;
            }
        if (e.properties.size() >= kMaxProperties)
            fail(p.where, p.name, "a model has at most " + std::to_string(kMaxProperties) + " different properties");
        e.properties.push_back(std::move(p));
    }

    // One level of recursion (a model inside a model, or a define inside a define);
    // both together are bounded, so hostile nesting cannot exhaust the stack.
    struct Nesting {
        Parser& parser;
        Nesting(Parser& p, const StageWhere& at) : parser(p) {
            if (++parser.nesting_ > kMaxRecursion)
                fail(at, "(", "models and defines nest deeper than " + std::to_string(kMaxRecursion) + " levels together");
        }
        ~Nesting() { --parser.nesting_; }
        Nesting(const Nesting&) = delete;
        Nesting& operator=(const Nesting&) = delete;
    };

    // Tokens read with the defines expanded: a legitimate world of a thousand robots reads a
    // few hundred thousand; the bound keeps a define blow-up to some hundred megabytes.
    static constexpr std::size_t kMaxWork = 2'000'000;
    static constexpr std::size_t kMaxProperties = 512;
    static constexpr int kMaxRecursion = 512;
    int nesting_ = 0;
    static constexpr std::size_t kMaxNesting = 256;  // ( ... ) within ( ... ): the parser recurses once per level
    const std::vector<Token>& t_;
    const StageLimits& limits_;
    std::vector<std::size_t> match_;
    std::map<std::string, Define> defines_;
    std::vector<std::string> expanding_;
    std::size_t entities_ = 0;
    std::size_t work_ = 0;
};

}  // namespace

StageDocument parse_stage_file(const std::string& path, const StageLimits& limits) {
    StageDocument doc;
    Lexer lexer(limits, doc);
    lexer.lex_file(path, nullptr, 0);
    doc.world = Parser(lexer.tokens, limits).parse();
    if (doc.world.where.file.empty()) doc.world.where = {path, 1};
    return doc;
}

StageDocument parse_stage_text(const std::string& text, const std::string& name, const std::string& base_dir,
                               const StageLimits& limits) {
    StageDocument doc;
    Lexer lexer(limits, doc);
    lexer.lex_text(text, name, base_dir, 0);
    doc.world = Parser(lexer.tokens, limits).parse();
    if (doc.world.where.file.empty()) doc.world.where = {name, 1};
    return doc;
}

}  // namespace troupe
