// The access token: asked for in a dialog when the server wants one and this browser's cookie lacks it.
import "./auth.css";
import { api } from "./api";
import { byId } from "./dom";

const MARKUP = `<form method="dialog" id="token-form">
    <p>This workbench needs its access token (printed by <code>heapseg serve</code>).</p>
    <input id="token-input" type="password" autocomplete="off" />
    <button type="submit">Open</button>
    <p id="token-error" class="status"></p>
  </form>`;

/** Resolves once the server accepts this page: at once when it needs no token or the cookie holds it. */
export async function authorize(): Promise<void> {
  const cfg = await api("GET", "/api/config");
  if (!cfg.token_required || cfg.authorized) return;
  const dialog = document.body.appendChild(document.createElement("dialog"));
  dialog.id = "token-dialog";
  dialog.innerHTML = MARKUP;
  dialog.showModal();
  const input = byId<HTMLInputElement>(dialog, "token-input"), error = byId(dialog, "token-error");
  await new Promise<void>((resolve) => {
    byId<HTMLFormElement>(dialog, "token-form").onsubmit = async (e) => {
      e.preventDefault();
      try {
        await api("POST", "/api/auth", { token: input.value });
        dialog.close();
        resolve();
      } catch {
        error.textContent = "wrong token";
      }
    };
  });
}
