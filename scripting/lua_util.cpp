// See lua_util.hpp. The C functions here make Lua API calls only: no C++ object with a
// destructor is alive when one of them can raise, so longjmp never skips a destructor.
#include "scripting/lua_util.hpp"

#include <cstdio>
#include <cstdlib>
#include <new>

namespace tiltops::scripting {
namespace {

// Allocator with a byte budget (the lua_Alloc contract of the reference manual, §4.6).
struct AllocBudget {
  std::size_t used = 0;
  std::size_t limit = 0;  // 0: unlimited
};

void* BudgetAlloc(void* ud, void* ptr, std::size_t osize, std::size_t nsize) noexcept {
  auto* budget = static_cast<AllocBudget*>(ud);
  if (ptr == nullptr) osize = 0;  // osize then encodes the type of the new object
  if (nsize == 0) {
    std::free(ptr);
    budget->used -= osize;
    return nullptr;
  }
  if (budget->limit != 0 && nsize > osize && nsize - osize > budget->limit - budget->used) {
    return nullptr;  // Lua raises LUA_ERRMEM ("not enough memory")
  }
  void* block = std::realloc(ptr, nsize);
  if (block != nullptr) budget->used = budget->used - osize + nsize;
  return block;
}

int Panic(lua_State* L) {
  // An error outside any protected call: a bug in the C++ side (lauxlib's panic does the same).
  const char* msg = lua_tostring(L, -1);
  std::fprintf(stderr, "tiltops: unprotected error in a Lua call: %s\n",
               msg != nullptr ? msg : "(error object is not a string)");
  return 0;  // Lua aborts
}

// load(chunk [, chunkname [, mode [, env]]]) with mode forced to "t". The original load is
// upvalue 1; the number of arguments is kept so that an absent env stays absent.
int LoadTextOnly(lua_State* L) {
  int nargs = lua_gettop(L);
  if (nargs < 3) {
    lua_settop(L, 2);          // stack: [chunk, chunkname|nil]
    lua_pushliteral(L, "t");   // stack: [chunk, chunkname, "t"]
    nargs = 3;
  } else {
    lua_pushliteral(L, "t");
    lua_replace(L, 3);         // stack: [chunk, chunkname, "t", env?]
  }
  lua_pushvalue(L, lua_upvalueindex(1));
  lua_insert(L, 1);  // stack: [load, chunk, chunkname, "t", env?]
  lua_call(L, nargs, LUA_MULTRET);  // load reports syntax errors as (nil, msg), never raises them
  return lua_gettop(L);
}

// Registry keys: their addresses are unique light userdata.
const char kInstructionLimitKey = 0;

void InstructionHook(lua_State* L, lua_Debug* /*ar*/) {
  // From now on fire at every instruction, so that a scenario cannot pcall its way past the
  // limit: the first instruction outside the innermost pcall raises again.
  lua_sethook(L, InstructionHook, LUA_MASKCOUNT, 1);
  luaL_where(L, 0);  // level 0 is the interrupted Lua function: "file.lua:12: "
  lua_rawgetp(L, LUA_REGISTRYINDEX, &kInstructionLimitKey);
  lua_concat(L, 2);  // stack: [..., "file.lua:12: scenario exceeded N Lua instructions ..."]
  lua_error(L);
}

}  // namespace

void LuaStateDeleter::operator()(lua_State* L) const noexcept {
  void* ud = nullptr;
  const lua_Alloc alloc = lua_getallocf(L, &ud);
  lua_close(L);
  if (alloc == BudgetAlloc) delete static_cast<AllocBudget*>(ud);
}

LuaStatePtr NewLuaState(std::size_t memory_limit_bytes) {
  auto budget = std::make_unique<AllocBudget>();
  budget->limit = memory_limit_bytes;
  lua_State* L = lua_newstate(BudgetAlloc, budget.get());
  if (L == nullptr) throw std::bad_alloc();
  budget.release();  // owned by the state now; LuaStateDeleter frees it
  lua_atpanic(L, Panic);
  lua_setwarnf(L, nullptr, nullptr);  // warn() is a no-op, as with luaL_newstate's default
  return LuaStatePtr(L);
}

int MessageHandler(lua_State* L) {
  const char* msg = lua_tostring(L, 1);
  if (msg == nullptr) {  // the error object is not a string (nor a number)
    if (luaL_callmeta(L, 1, "__tostring") && lua_type(L, -1) == LUA_TSTRING) {
      return 1;  // its __tostring is the message
    }
    msg = lua_pushfstring(L, "(error object is a %s value)", luaL_typename(L, 1));
  }
  luaL_traceback(L, L, msg, 1);  // stack: [err, (msg,) msg + traceback]
  return 1;
}

int ProtectedCall(lua_State* L, int nargs, int nresults) {
  const int base = lua_gettop(L) - nargs;  // the function's index
  lua_pushcfunction(L, MessageHandler);
  lua_insert(L, base);  // stack: [..., handler, f, args...]
  const int status = lua_pcall(L, nargs, nresults, base);
  lua_remove(L, base);  // stack: [..., results...] or [..., msg]
  return status;
}

std::string ToMessage(lua_State* L, int idx) {
  if (lua_type(L, idx) == LUA_TSTRING) {
    std::size_t len = 0;
    const char* s = lua_tolstring(L, idx, &len);
    return std::string(s, len);
  }
  return std::string("(error object is a ") + luaL_typename(L, idx) + " value)";
}

void OpenSandboxLibs(lua_State* L) {
  // linit.c's list, minus io, os, package and debug.
  static constexpr luaL_Reg kLibs[] = {
      {LUA_GNAME, luaopen_base},          {LUA_COLIBNAME, luaopen_coroutine},
      {LUA_TABLIBNAME, luaopen_table},    {LUA_STRLIBNAME, luaopen_string},
      {LUA_MATHLIBNAME, luaopen_math},    {LUA_UTF8LIBNAME, luaopen_utf8},
  };
  for (const luaL_Reg& lib : kLibs) {
    luaL_requiref(L, lib.name, lib.func, 1);
    lua_pop(L, 1);
  }
  lua_pushglobaltable(L);  // stack: [_G]
  lua_pushnil(L);
  lua_setfield(L, -2, "dofile");
  lua_pushnil(L);
  lua_setfield(L, -2, "loadfile");
  lua_getfield(L, -1, "load");               // stack: [_G, load]
  lua_pushcclosure(L, LoadTextOnly, 1);      // stack: [_G, LoadTextOnly]
  lua_setfield(L, -2, "load");               // stack: [_G]
  lua_pop(L, 1);
}

int LoadText(lua_State* L, std::string_view source, const std::string& chunkname) {
  return luaL_loadbufferx(L, source.data(), source.size(), chunkname.c_str(), "t");
}

void SetInstructionLimit(lua_State* L, int max_instructions, const char* what) {
  lua_pushfstring(L, "%s exceeded %d Lua instructions (an endless loop?)", what,
                  max_instructions);
  lua_rawsetp(L, LUA_REGISTRYINDEX, &kInstructionLimitKey);
  lua_sethook(L, InstructionHook, LUA_MASKCOUNT, max_instructions);
}

}  // namespace tiltops::scripting
