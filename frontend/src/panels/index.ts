// Every panel of the page, in page order within each slot: adding a panel is its module and one line here.
import type { PanelModule } from "../panel";
import { automatonPanel } from "./automaton";
import { digraphPanel } from "./digraph";
import { editorPanel } from "./editor";
import { leasePanel } from "./lease";
import { logPanel } from "./log";
import { rangePanel } from "./range";
import { runPanel } from "./run";
import { scenePanel } from "./scene";
import { sensorsPanel } from "./sensors";
import { statusPanel } from "./status";
import { timelinePanel } from "./timeline";
import { titlePanel } from "./title";
import { toolsPanel } from "./tools";
import { view3dPanel } from "./view3d";

export const PANELS: readonly PanelModule[] = [
  titlePanel,
  runPanel,
  scenePanel,
  leasePanel,
  view3dPanel,
  rangePanel,
  digraphPanel,
  automatonPanel,
  logPanel,
  editorPanel,
  sensorsPanel,
  toolsPanel,
  timelinePanel,
  statusPanel,
];
