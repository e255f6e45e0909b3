"""The live book's answer to the requests JupyterLite cancels after an error (``rgo.workbook.lite.CANCELLED``,
``ABORTED``, ``_aborted_replies``), run in Node on JupyterLite 0.6.4's own code for a message's turn at the kernel
(copied below as its bundle has it), with a lock and a kernel that record what happens: no browser, no build.

The browser test (``test_lite``'s ``_unquoted_answer``) checks what a student sees; this one what the kernel
service sends for each kind of message, and that a site whose code is not the one known is refused.
"""
import json
import shutil
import subprocess

import pytest
from conftest import REQUIRED

from rgo.workbook import lite

#: jupyterlite-core 0.6.4's kernel service, where a message from the notebook waits for its turn at the kernel
#: (``build/html/lite/build/100.*.js``; ``h`` the kernel's lock, ``r`` the kernel, ``s`` the message)
SERVICE = ('(async e=>{try{await h.runExclusive((async()=>{await r.ready,await r.handleMessage(e)}))}catch(e){if(!(e '
           'instanceof Error&&e.message.includes("request for lock canceled")))throw e}})(s)')

#: a lock whose turn is refused as ``how`` says (cancelled, another error, or given), a kernel that records what it
#: is asked and sends, and the service's code run on one message; prints the record as JSON
HARNESS = """
const [how, type] = process.argv.slice(-2);
const sent = [];
const h = {runExclusive: async f => {
    if (how === 'cancelled') throw new Error('request for lock canceled');
    if (how === 'broken') throw new Error('the lock broke');
    return f(); }};
const r = {ready: Promise.resolve(), handleMessage: async m => sent.push(['handled', m.header.msg_id]),
           _busy: m => sent.push(['busy', m.header.msg_id]), _idle: m => sent.push(['idle', m.header.msg_id]),
           _sendMessage: m => sent.push(['sent', m])};
const s = {header: {msg_id: 'm1', msg_type: type, session: 'S', username: 'u', version: '5.3'}, content: {}};
(CODE).then(() => console.log(JSON.stringify({sent})), err => console.log(JSON.stringify({sent, threw: err.message})));
"""


def _run(code, how, msg_type):
    node = shutil.which("node")
    if node is None:
        if REQUIRED:
            pytest.fail("RGO_REQUIRE_BROWSER=1 but node (Node.js, which builds the live book) is not on PATH")
        pytest.skip("node (Node.js) is not on PATH")
    r = subprocess.run([node, "-e", HARNESS.replace("CODE", code), "--", how, msg_type], capture_output=True,
                       text=True, timeout=60)
    assert r.returncode == 0, r.stderr
    return json.loads(r.stdout)


def test_jupyterlites_own_code_drops_a_cancelled_request_without_a_word():
    """The fault, shown on the code as JupyterLite ships it: a cancelled execute request gets nothing."""
    assert _run(SERVICE, "cancelled", "execute_request") == {"sent": []}


def test_a_cancelled_execute_request_is_answered_as_ipykernel_answers_an_aborted_one():
    """Patched, a cancelled execute request gets busy, an "aborted" reply to it on the shell channel, then idle;
    a request given its turn is handled as before; another error of the lock still propagates; a cancelled
    request of another kind (a completion) gets no reply."""
    patched, n = lite.CANCELLED.subn(lite.ABORTED, SERVICE)
    assert n == 1
    got = _run(patched, "cancelled", "execute_request")["sent"]
    assert [k for k, _ in got] == ["busy", "sent", "idle"] and got[0][1] == got[2][1] == "m1", got
    reply = got[1][1]
    assert reply["header"]["msg_type"] == "execute_reply" and reply["channel"] == "shell"
    assert reply["parent_header"]["msg_id"] == "m1" and reply["header"]["session"] == "S"
    assert reply["content"]["status"] == "aborted" and reply["header"]["msg_id"] != "m1"
    assert _run(patched, "given", "execute_request") == {"sent": [["handled", "m1"]]}
    assert _run(patched, "broken", "execute_request") == {"sent": [], "threw": "the lock broke"}
    assert _run(patched, "cancelled", "complete_request") == {"sent": []}


def test_the_site_is_patched_once_and_a_site_of_unknown_code_is_refused(tmp_path):
    """``_aborted_replies`` patches the one script that has the service, leaves it patched on a second run, and
    refuses a site where the code is not found (another JupyterLite) with a message naming the folder."""
    build = tmp_path / "build"
    build.mkdir()
    (build / "100.js").write_text("var a=1;" + SERVICE + ";", encoding="utf-8")
    (build / "other.js").write_text("var b=2;", encoding="utf-8")
    lite._aborted_replies(tmp_path)
    once = (build / "100.js").read_text(encoding="utf-8")
    assert once.count(lite.ABORTED_MARK) == 1 and (build / "other.js").read_text(encoding="utf-8") == "var b=2;"
    lite._aborted_replies(tmp_path)
    assert (build / "100.js").read_text(encoding="utf-8") == once
    (build / "100.js").write_text("var a=1;", encoding="utf-8")
    with pytest.raises(lite.LiteError, match=r"kernel service was found 0 times.*build"):
        lite._aborted_replies(tmp_path)
