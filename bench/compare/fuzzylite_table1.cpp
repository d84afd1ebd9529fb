// Table 1 of the paper (25 rules, max-min Mamdani, centroid) in fuzzylite's C++ library, timed.
// Built and run by bench/compare/run.py:  fuzzylite_table1 INPUTS.txt RESOLUTION REPEATS
// Prints one JSON object: the median time of one evaluation and the outputs, in input order.
#include <fl/Headers.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <utility>
#include <vector>

using namespace fl;

static const char* NAMES[5] = {"NB", "NS", "Z", "PS", "PB"};
static const int TABLE1[5][5] = {
    {0, 0, 1, 1, 2}, {0, 1, 1, 2, 3}, {1, 1, 2, 3, 3}, {1, 2, 3, 3, 4}, {2, 3, 3, 4, 4}};

template <typename V>
static void add_terms(V* v) {
    for (int i = 0; i < 5; ++i) {
        double c = -1.0 + 0.5 * i;
        v->addTerm(new Triangle(NAMES[i], c - 0.5, c, c + 0.5));
    }
}

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr, "usage: fuzzylite_table1 INPUTS.txt RESOLUTION REPEATS\n");
        return 2;
    }
    std::vector<std::pair<double, double>> inputs;
    std::ifstream in(argv[1]);
    double a, b;
    while (in >> a >> b) inputs.emplace_back(a, b);
    int resolution = std::atoi(argv[2]);
    int repeats = std::max(1, std::atoi(argv[3]));
    if (inputs.empty()) {
        std::fprintf(stderr, "fuzzylite_table1: no inputs in %s\n", argv[1]);
        return 2;
    }

    Engine* engine = new Engine;
    engine->setName("table1");
    InputVariable* e = new InputVariable;
    e->setName("e");
    e->setRange(-1.0, 1.0);
    add_terms(e);
    engine->addInputVariable(e);
    InputVariable* de = new InputVariable;
    de->setName("de");
    de->setRange(-1.0, 1.0);
    add_terms(de);
    engine->addInputVariable(de);
    OutputVariable* u = new OutputVariable;
    u->setName("u");
    u->setRange(-1.0, 1.0);
    u->setAggregation(new Maximum);
    u->setDefuzzifier(new Centroid(resolution));
    u->setDefaultValue(fl::nan);
    add_terms(u);
    engine->addOutputVariable(u);
    RuleBlock* rules = new RuleBlock;
    rules->setConjunction(new Minimum);
    rules->setDisjunction(new Maximum);
    rules->setImplication(new Minimum);
    rules->setActivation(new General);
    for (int i = 0; i < 5; ++i)
        for (int j = 0; j < 5; ++j) {
            std::string text = std::string("if e is ") + NAMES[i] + " and de is " + NAMES[j] +
                               " then u is " + NAMES[TABLE1[i][j]];
            rules->addRule(Rule::parse(text, engine));
        }
    engine->addRuleBlock(rules);
    std::string status;
    if (!engine->isReady(&status)) {
        std::fprintf(stderr, "fuzzylite_table1: engine not ready: %s\n", status.c_str());
        return 1;
    }

    std::vector<double> outputs;
    for (auto& p : inputs) {
        e->setValue(p.first);
        de->setValue(p.second);
        engine->process();
        outputs.push_back(u->getValue());
    }
    std::vector<double> per_eval;
    volatile double sink = 0.0;
    for (int r = 0; r < repeats; ++r) {
        auto t0 = std::chrono::steady_clock::now();
        for (auto& p : inputs) {
            e->setValue(p.first);
            de->setValue(p.second);
            engine->process();
            sink = sink + u->getValue();
        }
        auto t1 = std::chrono::steady_clock::now();
        per_eval.push_back(std::chrono::duration<double>(t1 - t0).count() / inputs.size());
    }
    std::sort(per_eval.begin(), per_eval.end());
    std::printf("{\"engine\":\"fuzzylite %s (C++), Centroid(%d)\",\"inputs\":%zu,\"repeats\":%d,\"median_s\":%.6e,\"outputs\":[",
                fuzzylite::version().c_str(), resolution, inputs.size(), repeats, per_eval[per_eval.size() / 2]);
    for (size_t i = 0; i < outputs.size(); ++i) std::printf("%s%.17g", i ? "," : "", outputs[i]);
    std::printf("]}\n");
    delete engine;
    return 0;
}
