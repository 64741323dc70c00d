// A thin Unity component over DirectorRig: it only moves values between Transforms and the
// rig. Put the scene mesh (OBJ/glTF/FBX, exported in Unity's frame) under StreamingAssets.
using System.IO;
using UnityEngine;
using DroneCine;
using DroneCine.Samples;

public sealed class DroneCineDirector : MonoBehaviour
{
    [SerializeField] string sceneFile = "scene.obj";   // under Application.streamingAssetsPath
    [SerializeField] bool buildRoadmap = true;
    [SerializeField] Transform actorA = null;           // the framed point: the actor's head
    [SerializeField] Transform actorB = null;
    [SerializeField] Transform cameraDrone = null;      // moved onto the plan each frame

    DirectorRig rig;
    Vector3 lastA, lastB;

    void Start()
    {
        rig = new DirectorRig(Path.Combine(Application.streamingAssetsPath, sceneFile), UpAxis.YLeft, buildRoadmap);
        rig.AddActor(V(actorA.position), actorA.eulerAngles.y);
        rig.AddActor(V(actorB.position), actorB.eulerAngles.y);
        rig.AddDrone(V(cameraDrone.position), cameraDrone.eulerAngles.y);
        rig.FrameActors(0, 0, 1);
        lastA = actorA.position;
        lastB = actorB.position;
    }

    void Update()
    {
        float dt = Time.deltaTime;
        if (rig == null || dt <= 0) return;
        rig.SetActor(0, V(actorA.position), actorA.eulerAngles.y, V((actorA.position - lastA) / dt));
        rig.SetActor(1, V(actorB.position), actorB.eulerAngles.y, V((actorB.position - lastB) / dt));
        lastA = actorA.position;
        lastB = actorB.position;
        rig.Step(dt);
        rig.FollowGoals();
        UnityVector3 p = rig.Position(0);
        UnityQuaternion q = rig.CameraRotation(0);
        cameraDrone.SetPositionAndRotation(new Vector3(p.x, p.y, p.z), new Quaternion(q.x, q.y, q.z, q.w));
    }

    void OnDestroy()
    {
        if (rig != null) rig.Dispose();
        rig = null;
    }

    static UnityVector3 V(Vector3 v) { return new UnityVector3(v.x, v.y, v.z); }
}
