/* Written for fixedlight by a helper who had read only the README (the first "new user" trial of
 * programs, issue 12); kept as written. Its events wait between key presses, so the idle rotation
 * runs on: it found that `wait` fired no timers and ran no idle function.
 *
 * a) rotating lit torus, idle-driven; '1' toggles GL_LIGHT1, 's' flat/smooth, ESC quits.
   FL_FRAMES=N in the environment: exit after N frames (for tracing). */
#include <GL/glut.h>
#include <stdlib.h>
#include <stdio.h>

static int light1_on = 1, smooth = 1, frames = 0, max_frames = 0;
static float angle = 0.0f;

static void init(void)
{
    GLfloat l0_pos[] = { 2.0f, 3.0f, 4.0f, 0.0f };
    GLfloat l0_dif[] = { 0.9f, 0.85f, 0.8f, 1.0f };
    GLfloat l1_pos[] = { -3.0f, -1.0f, 2.0f, 1.0f };
    GLfloat l1_dif[] = { 0.2f, 0.3f, 0.9f, 1.0f };
    GLfloat l1_spec[] = { 0.5f, 0.5f, 1.0f, 1.0f };
    GLfloat mat_amb[] = { 0.2f, 0.1f, 0.05f, 1.0f };
    GLfloat mat_dif[] = { 0.8f, 0.5f, 0.2f, 1.0f };
    GLfloat mat_spec[] = { 1.0f, 1.0f, 1.0f, 1.0f };

    glClearColor(0.1f, 0.1f, 0.15f, 1.0f);
    glEnable(GL_DEPTH_TEST);
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    glLightfv(GL_LIGHT0, GL_POSITION, l0_pos);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, l0_dif);
    glLightfv(GL_LIGHT1, GL_POSITION, l1_pos);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, l1_dif);
    glLightfv(GL_LIGHT1, GL_SPECULAR, l1_spec);
    glLightf(GL_LIGHT1, GL_LINEAR_ATTENUATION, 0.1f);
    glMaterialfv(GL_FRONT, GL_AMBIENT, mat_amb);
    glMaterialfv(GL_FRONT, GL_DIFFUSE, mat_dif);
    glMaterialfv(GL_FRONT, GL_SPECULAR, mat_spec);
    glMaterialf(GL_FRONT, GL_SHININESS, 40.0f);
}

static void reshape(int w, int h)
{
    glViewport(0, 0, w, h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glFrustum(-1.0 * w / h, 1.0 * w / h, -1.0, 1.0, 2.0, 20.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
}

static void display(void)
{
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glShadeModel(smooth ? GL_SMOOTH : GL_FLAT);
    glPushMatrix();
    glTranslatef(0.0f, 0.0f, -6.0f);
    glRotatef(angle, 1.0f, 0.6f, 0.2f);
    glutSolidTorus(0.5, 1.4, 24, 40);
    glPopMatrix();
    glutSwapBuffers();
    frames++;
    if (max_frames && frames >= max_frames)
        exit(0);
}

static void idle(void)
{
    angle = glutGet(GLUT_ELAPSED_TIME) * 0.05f;
    glutPostRedisplay();
}

static void keyboard(unsigned char key, int x, int y)
{
    (void)x; (void)y;
    switch (key) {
    case '1':
        light1_on = !light1_on;
        if (light1_on) glEnable(GL_LIGHT1); else glDisable(GL_LIGHT1);
        break;
    case 's': smooth = !smooth; break;
    case 27: exit(0);
    }
    glutPostRedisplay();
}

int main(int argc, char **argv)
{
    const char *f = getenv("FL_FRAMES");
    if (f) max_frames = atoi(f);
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_DOUBLE | GLUT_RGB | GLUT_DEPTH);
    glutInitWindowSize(320, 240);
    glutCreateWindow("torus");
    init();
    glutReshapeFunc(reshape);
    glutDisplayFunc(display);
    glutKeyboardFunc(keyboard);
    glutIdleFunc(idle);
    glutMainLoop();
    return 0;
}
