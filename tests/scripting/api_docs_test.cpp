// scripting/api_docs: one table binds and documents each function, so the reference cannot
// drift from what a procedure can reach. These tests walk the real procedure environment
// (the API table OpenProcedureApi builds) and hold it to the docs, both ways.
#include "scripting/api_docs.hpp"

#include <gtest/gtest.h>

#include <set>
#include <string>

#include "control/session.hpp"
#include "scripting/api_support.hpp"
#include "scripting/procedure_api.hpp"
#include "scripting/sandbox.hpp"
#include "scripting/scenario_loader.hpp"

namespace tiltops::scripting {
namespace {

// The keys of the table at idx (a read-only proxy: its real table, the metatable's __index).
std::set<std::string> Keys(lua_State* L, int idx) {
  idx = lua_absindex(L, idx);
  std::set<std::string> keys;
  if (lua_getmetatable(L, idx) != 0) {  // stack: [..., mt]
    lua_getfield(L, -1, "__index");     // stack: [..., mt, real]
    if (lua_type(L, -1) == LUA_TTABLE) {
      lua_pushnil(L);
      while (lua_next(L, -2) != 0) {
        if (lua_type(L, -2) == LUA_TSTRING) keys.insert(lua_tostring(L, -2));
        lua_pop(L, 1);
      }
    }
    lua_pop(L, 2);
  }
  lua_pushnil(L);
  while (lua_next(L, idx) != 0) {  // a plain table's own keys too
    if (lua_type(L, -2) == LUA_TSTRING) keys.insert(lua_tostring(L, -2));
    lua_pop(L, 1);
  }
  return keys;
}

class ProcedureEnvironment : public ::testing::Test {
 protected:
  ProcedureEnvironment() : session_(LoadScenarioFile(DefaultScenarioPath())), e_(session_, EngineOptions{}) {
    e_.L = NewLuaState(e_.options.memory_limit_bytes);
    L_ = e_.L.get();
    SetEngineOf(L_, &e_);
    OpenSandboxLibs(L_);
    lua_pushcfunction(L_, OpenProcedureApi);
    lua_pushlightuserdata(L_, &e_);
    if (ProtectedCall(L_, 1, 0) != LUA_OK) ADD_FAILURE() << ToMessage(L_, -1);
    lua_rawgeti(L_, LUA_REGISTRYINDEX, e_.api_ref);  // stack: [api]
  }
  ~ProcedureEnvironment() override { e_.Release(); }

  control::Session session_;
  EngineState e_;
  lua_State* L_ = nullptr;
};

TEST_F(ProcedureEnvironment, EveryGlobalIsDocumentedAndEveryDocumentedGlobalExists) {
  std::set<std::string> documented;
  for (const ApiLibrary* lib : ApiLibraries()) {
    if (lib->name != nullptr) {
      documented.insert(lib->name);
    } else {
      for (const ApiFunction& f : lib->functions) documented.insert(f.name);
    }
  }
  for (const ApiField& f : BaseFunctions()) documented.insert(f.name);
  for (const ApiField& f : StandardLibraries()) documented.insert(f.name);
  for (const PreludeDoc& d : PreludeDocs()) documented.insert(d.name);
  documented.insert("scenario");
  const std::set<std::string> reachable = Keys(L_, 1);
  for (const std::string& name : reachable) EXPECT_TRUE(documented.count(name)) << name << " is reachable but not documented";
  for (const std::string& name : documented) EXPECT_TRUE(reachable.count(name)) << name << " is documented but not reachable";
  EXPECT_GT(reachable.size(), 40u);
}

TEST_F(ProcedureEnvironment, EveryLibraryMemberIsDocumentedAndEveryDocumentedMemberExists) {
  int libraries = 0;
  for (const ApiLibrary* lib : ApiLibraries()) {
    if (lib->name == nullptr) continue;
    ++libraries;
    lua_getfield(L_, 1, lib->name);  // stack: [api, proxy]
    const std::set<std::string> members = Keys(L_, -1);
    lua_pop(L_, 1);
    std::set<std::string> documented;
    for (const ApiFunction& f : lib->functions) documented.insert(f.name);
    EXPECT_EQ(members, documented) << lib->name;
    EXPECT_EQ(lib->call != nullptr, lib->call_doc != nullptr) << lib->name << ": a __call is documented with it";
  }
  EXPECT_GE(libraries, 10);
}

TEST(ApiDocs, EveryEntryHasItsSignatureAndADocString) {
  for (const ApiLibrary* lib : ApiLibraries()) {
    EXPECT_NE(std::string(lib->title), "");
    for (const ApiFunction& f : lib->functions) {
      EXPECT_NE(f.args, nullptr) << f.name;
      EXPECT_NE(f.fn, nullptr) << f.name;
      EXPECT_GT(std::string(f.doc).size(), 10u) << f.name;
    }
  }
  for (const PreludeDoc& d : PreludeDocs()) EXPECT_GT(d.doc.size(), 10u) << d.name;
  for (const ApiFunction& m : CommandHandleMethods()) EXPECT_GT(std::string(m.doc).size(), 10u) << m.name;
  for (const ApiField& f : CommandHandleFields()) EXPECT_GT(std::string(f.doc).size(), 5u) << f.name;
}

TEST(ApiDocs, PreludeDocumentsWhatItDefines) {
  // The prelude's own names (ApiGlobals reads them by running it) each have a doc entry.
  std::set<std::string> documented;
  for (const PreludeDoc& d : PreludeDocs()) documented.insert(d.name);
  for (const char* name : {"step", "precondition", "wait_check", "pcall", "xpcall", "coroutine"}) {
    EXPECT_TRUE(documented.count(name)) << name;
  }
  EXPECT_EQ(documented.size(), PreludeDocs().size()) << "a name documented twice";
}

TEST(ApiDocs, CommandArgumentsAreTheSpecsOnes) {
  // cmd.NAME's documented arguments name every argument `tiltops check` and the binding take.
  for (const CommandSpec& spec : CommandSpecs()) {
    const ApiFunction* f = nullptr;
    for (const ApiLibrary* lib : ApiLibraries()) {
      if (lib->name == nullptr || std::string(lib->name) != "cmd") continue;
      for (const ApiFunction& g : lib->functions) {
        if (std::string(g.name) == spec.name) f = &g;
      }
    }
    ASSERT_NE(f, nullptr) << spec.name;
    for (const ArgSpec& a : spec.args) {
      if (a.name == nullptr) break;
      EXPECT_NE(std::string(f->args).find(a.name), std::string::npos) << "cmd." << spec.name << " does not document " << a.name;
    }
  }
}

TEST_F(ProcedureEnvironment, ScenarioDocNamesEveryField) {
  lua_getfield(L_, 1, "scenario");  // stack: [api, scenario]
  const std::string doc = kScenarioTableDoc;
  int n = 0;
  for (const std::string& key : Keys(L_, -1)) {
    EXPECT_NE(doc.find(key), std::string::npos) << "scenario." << key;
    ++n;
    lua_getfield(L_, -1, key.c_str());
    if (lua_type(L_, -1) == LUA_TTABLE) {
      for (const std::string& sub : Keys(L_, -1)) {
        EXPECT_NE(doc.find(key + "{"), std::string::npos) << key;
        EXPECT_NE(doc.find(sub), std::string::npos) << "scenario." << key << "." << sub;
        ++n;
      }
    }
    lua_pop(L_, 1);
  }
  EXPECT_GT(n, 40);
}

TEST(ApiDocs, ReferenceListsEveryFunctionInBothForms) {
  for (const bool markdown : {false, true}) {
    const std::string page = ProcedureApiReference(markdown);
    for (const ApiLibrary* lib : ApiLibraries()) {
      for (const ApiFunction& f : lib->functions) {
        const std::string name = lib->name == nullptr ? std::string(f.name) : std::string(lib->name) + "." + f.name;
        EXPECT_NE(page.find(name + f.args), std::string::npos) << name;
      }
    }
    EXPECT_NE(page.find("c:wait("), std::string::npos);
    EXPECT_NE(page.find("step(name, fn"), std::string::npos);
  }
}

}  // namespace
}  // namespace tiltops::scripting
